// mlsurf: multi-level partition of unity implicits (Ohtake et al. 2003).
#pragma once
#include <mlsurf/point_index.h>
#include <mlsurf/types.h>
#include <mlsurf/weights.h>

#include <cstddef>
#include <memory>
#include <vector>

namespace mlsurf {

/// \brief Options of Mpu_function.
struct Mpu_options {
  /// A cell whose fit lies farther than this from a point of its ball
  /// (Taubin's distance |Q|/‖∇Q‖) splits into eight (default a quarter of
  /// the mean spacing).
  Relative_length tolerance{Relative_length::Unit::spacing, 0.25};
  /// A ball holding fewer points grows until it holds this many (Ohtake's
  /// N_min); such a cell does not split further.
  std::size_t min_points = 15;
  /// A cell's ball has this × the cell's diagonal as its radius (Ohtake's α).
  double ball = 0.75;
  int max_depth = 12;
  /// A ball that neither quadric fits, whose normals fall into two or three
  /// clusters at least this many degrees apart, is a crease or a corner: it
  /// fits each cluster's sheet and joins them sharply (0: never).
  double sharp_angle = 30;

  void validate() const;  ///< \throws Error
};

/// \brief f(x) = Σ wᵢ(x) Qᵢ(x) / Σ wᵢ(x) over the leaves of an octree, Qᵢ a
/// local fit of the points in cell i's ball and wᵢ a Wendland weight of
/// that ball.
///
/// Each cell fits, in its ball, a quadratic height function over the plane
/// of the points' weighted mean normal (Ohtake's bivariate quadric): Q(x) =
/// (x − o)·n − h(u, v), negative inside; where that misses the tolerance,
/// a general quadric through the points and along their normals that
/// meets it and fits a hundred times better (a sphere, a cylinder); where
/// neither does and the ball (of at most 1000 points) holds a crease or a
/// corner, one height function per cluster of its normals, joined by max
/// (convex) or min (concave), so the edge stays sharp. A cell splits while the fit is
/// farther than the tolerance from one of its points or its normals point
/// more than 90° apart (two sheets, or a crease), down to max_depth; at
/// that depth it keeps the fit it has. Cells whose ball lies farther than
/// `reach` from every point get no fit: f is defined within `reach` of the
/// data (value() says where). Building is parallel and deterministic.
class Mpu_function {
 public:
  /// `spacing` and `diagonal` resolve the tolerance; on noise of σ
  /// `noise` (0: none) it is at least 4σ, which the largest residual of a
  /// ball's points reaches under noise alone, so that the cells stop
  /// splitting where they average the noise rather than fit it.
  /// \throws Error on fewer than min_points points, or a size mismatch.
  Mpu_function(const std::vector<Point>& points, const std::vector<Vector>& normals, const Mpu_options& options,
               double spacing, double diagonal, double reach, double noise = 0);
  /// The same over an index of the points one already has (normals in its
  /// points' order); the index is used during construction only.
  Mpu_function(const Point_index& index, const std::vector<Vector>& normals, const Mpu_options& options,
               double spacing, double diagonal, double reach, double noise = 0);
  ~Mpu_function();
  Mpu_function(Mpu_function&&) noexcept;
  Mpu_function& operator=(Mpu_function&&) noexcept;

  /// f(x) into `value` and ∇f into `gradient` when given; false where no
  /// cell's ball holds x. Thread-safe.
  bool evaluate(const Point& x, double& value, Vector* gradient = nullptr) const;

  std::size_t cell_count() const;  ///< fitted leaves
  double max_error() const;        ///< the largest fitting error of a leaf
  std::size_t sharp_cell_count() const;  ///< leaves that fit a crease or a corner
  double tolerance() const;        ///< the tolerance asked for, absolute
  int depth() const;               ///< of the deepest leaf

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace mlsurf
