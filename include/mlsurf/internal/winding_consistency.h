// Normal orientation from winding-number normal consistency (WNNC).
#pragma once
#include <mlsurf/types.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace mlsurf::internal {

/// \brief The three sums of WNNC over one point set, each point both a source
/// and a target, with the kernel K(x, y) = (y − x)/‖y − x‖³ cut to zero
/// within `width` (which also drops a point's own term):
/// - (Aμ)_i = Σ_j K(p_i, p_j)·μ_j, 4π times the winding number of the dipoles
///   μ_j at p_i;
/// - (Aᵀs)_j = Σ_i s_i K(p_i, p_j), its transpose;
/// - (Gμ)_i = −∇ₓ Σ_j K(x, p_j)·μ_j at x = p_i, which points outwards where
///   μ does.
///
/// Sums run over a kd-tree of the points (median splits on the widest axis):
/// a node farther than β times its radius from the target, and beyond the
/// cut from every point of it, contributes its total dipole (or charge) at
/// its centre. A target's traversal is fixed by the tree, so the sums do not
/// depend on the thread count.
class Winding_consistency_sums {
 public:
  explicit Winding_consistency_sums(const std::vector<Point>& points);

  std::size_t size() const { return order_.size(); }
  void apply_a(const std::vector<Vector>& mu, double width, std::vector<double>& out) const;
  void apply_at(const std::vector<double>& s, double width, std::vector<Vector>& out) const;
  void apply_g(const std::vector<Vector>& mu, double width, std::vector<Vector>& out) const;

  /// The same sums term by term, without the tree (for tests).
  static void brute_force_a(const std::vector<Point>& points, const std::vector<Vector>& mu, double width,
                            std::vector<double>& out);
  static void brute_force_at(const std::vector<Point>& points, const std::vector<double>& s, double width,
                             std::vector<Vector>& out);
  static void brute_force_g(const std::vector<Point>& points, const std::vector<Vector>& mu, double width,
                            std::vector<Vector>& out);

 private:
  struct Node {
    double centre[3];
    double radius;
    std::uint32_t begin, end;
    std::int32_t left = -1, right = -1;
  };
  enum class Sum { a, at, g };
  // Σ over the tree at every point, from per-point sources (3 doubles for a
  // dipole, 1 for a charge) in tree order; 1 or 3 doubles out per point.
  void sum(Sum kind, const std::vector<double>& sources, double width, std::vector<double>& out) const;
  std::int32_t build(std::uint32_t begin, std::uint32_t end, const std::vector<Point>& points);
  std::vector<double> dipole_sources(const std::vector<Vector>& mu) const;

  std::vector<Node> nodes_;
  std::vector<std::uint32_t> order_;  // tree position -> point index
  std::vector<double> x_, y_, z_;     // the points in tree order
};

/// \brief Outward unit normals by WNNC (Lin, Shi, Liu 2024, "Fast and
/// globally consistent normal orientation based on the winding number normal
/// consistency"): from μ = 0, each iteration takes a steepest-descent step of
/// ‖Aμ − ½‖² (the point-set Gauss formula asks for w = ½ on the surface),
/// then turns each μ_i to Gμ at p_i, keeping its length. The cut width falls
/// linearly from `width_max` to `width_min` over the iterations, so the
/// first ones settle the global orientation and the last ones the detail.
/// `progress(fraction)` is called after each iteration; false cancels (the
/// function then returns an empty vector).
std::vector<Vector> winding_consistency_normals(const std::vector<Point>& points, double width_min,
                                                double width_max, int iterations,
                                                const std::function<bool(double)>& progress = {});

}  // namespace mlsurf::internal
