// mlsurf: projection onto the MLS surface of a point set, and the smoothing
// and resampling built on it.
#pragma once
#include <mlsurf/mls_implicit_function.h>
#include <mlsurf/types.h>
#include <mlsurf/weights.h>

#include <memory>
#include <string>
#include <vector>

namespace mlsurf {

/// \brief How a point is moved onto the surface the points define.
///
/// The surface is the set of fixed points of the projection; every method
/// iterates its step until a step moves the point less than `tolerance` × h
/// or `max_iterations` steps are taken, so that projecting a projected point
/// leaves it where it is (to that tolerance).
struct Projection_options {
  enum class Method {
    /// Levin's MLS projection (Levin 2003; Alexa et al. 2003's point-set
    /// surfaces): at r, the reference plane H through q = r + t·n that
    /// minimises Σ (n·(pᵢ − q))² θ(‖pᵢ − q‖), and the polynomial G of
    /// `degree` over H fitted to the heights n·(pᵢ − q) with the same
    /// weights; r moves to q + G(0)·n, its normal is H's tilted by ∇G(0).
    /// Each step finds the plane by its own fixed-point iteration (weights
    /// at q, the weighted plane's normal, q moved to r's foot on it) until q
    /// moves less than `tolerance` × h, the next step starting from the
    /// last plane. θ(d) = (1 − d²/h²)⁴. Needs no normals.
    levin,
    /// Adamson and Alexa 2004's simple point-set-surface projection: with
    /// a(x) the weighted mean of the points and n(x) the weighted mean of
    /// their normals at x (weights θ as levin's), x ← x − (n·(x − a)) n.
    /// Needs oriented normals.
    pss,
    /// The almost-orthogonal projection onto the zero set of one of mlsurf's
    /// implicit functions (`function`: constraint, normal, IMLS, RIMLS,
    /// APSS or auto): Newton steps x ← x − f ∇f / ‖∇f‖², each at most h,
    /// the same steps `reconstruct --project` takes for mesh vertices.
    /// Needs oriented normals.
    implicit
  };
  Method method = Method::levin;
  /// Degree 0..3 of Levin's polynomial over the reference plane (0: the
  /// plane); −1, the default: 3 on exact samples, which it then reproduces
  /// more closely, 2 on noisy ones, where a cubic's gradient is noisier.
  int degree = -1;
  /// The support h of levin and pss: 6 mean spacings, and where the cloud
  /// is noisy at least 1.3·(σ·s·D)^(1/3) (σ the noise, s the mean spacing, D
  /// the diagonal), where the fit's bias and the noise it leaves balance on
  /// a detailed shape. levin then widens it by 2^(1/4) at a time, up to 2×,
  /// while Stein's risk estimate on 1000 of the points falls, so that a
  /// smoother shape averages more noise away (doc/smoothing.md). The
  /// implicit method takes its function's radius.
  Relative_length radius{Relative_length::Unit::spacing, 6.0};
  bool radius_given = false;  ///< use `radius` as given, without the noise rule
  int max_iterations = 20;    ///< projection steps at most
  double tolerance = 1e-9;    ///< × h: a step shorter than this ends the projection
  /// For Method::implicit: the function projected onto (its radius is the
  /// one this projection's h follows only when its own is not set).
  Mls_options function;
  int threads = 0;  ///< 0: all cores

  void validate() const;  ///< \throws Error
  /// "levin", "pss", or a method of Mls_options ("auto", "constraint",
  /// "normal", "imls", "rimls", "apss"), which selects Method::implicit
  /// with that function. \throws Error on anything else
  void set_method(const std::string& name);
  std::string method_name() const;
};

/// One support Levin's projection tried on a noisy cloud, and Stein's
/// unbiased estimate of its mean squared error along the normal, less a
/// constant: the trials compare by it, but it is no error of its own, since
/// it subtracts σ², which the noise reading knows to a few percent only.
struct Support_trial {
  double radius = 0;  ///< absolute
  double risk = 0;    ///< squared length
};

/// A projected point: where it went and its unit normal there.
struct Projected_point {
  Point point;
  Vector normal{0, 0, 0};
  int iterations = 0;
  /// Every step found enough points in support (or, for the implicit
  /// method, a gradient): the point lies on the surface's approximation.
  /// Where this is false the point is where the last good step left it.
  bool supported = false;
  bool converged = false;  ///< the last step moved less than the tolerance (implicit: |f| fell below it)
};

/// \brief The projection operator of a point cloud. Built once (a kd-tree,
/// the scale, the noise reading, and for Method::implicit the function);
/// project() is const and thread-safe.
class Mls_projection {
 public:
  /// \throws Error for an empty cloud, or for pss and implicit without normals.
  explicit Mls_projection(const Point_cloud& cloud, const Projection_options& options = {});
  ~Mls_projection();
  Mls_projection(Mls_projection&&) noexcept;
  Mls_projection& operator=(Mls_projection&&) noexcept;

  Projected_point project(const Point& x) const;
  /// Every point of `xs`, in parallel; the result does not depend on the
  /// thread count.
  std::vector<Projected_point> project(const std::vector<Point>& xs) const;

  double radius() const;        ///< h, absolute
  /// For levin on a noisy cloud with the default support: the supports
  /// tried, the rule's first, and the risk estimate of each (radius() is the
  /// one of least risk). Empty otherwise.
  const std::vector<Support_trial>& support_trials() const;
  double mean_spacing() const;  ///< of the cloud
  const Projection_options& options() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// What smooth_point_set() made.
struct Smoothing {
  Point_cloud cloud;
  double radius = 0;            ///< the support h it used, absolute
  std::vector<Support_trial> support_trials;  ///< as Mls_projection::support_trials()
  std::size_t unsupported = 0;  ///< points left where they were: too few neighbours
};

/// \brief Every point of `cloud` projected onto its own MLS surface. The
/// normals are the projection's, turned to agree with the input's where the
/// cloud has normals and oriented by orient_normals() where it has none;
/// `keep_normals` keeps the input's instead. Points whose projection fails
/// (too few neighbours) keep their place and normal.
Smoothing smooth_point_set(const Point_cloud& cloud, const Projection_options& options = {},
                           bool keep_normals = false);

/// What resample_point_set() is to make: points `spacing` apart (absolute),
/// or, where `spacing` is 0, about `count` of them.
struct Resampling_target {
  double spacing = 0;
  std::size_t count = 0;
};

/// What resample_point_set() made.
struct Resampling {
  Point_cloud cloud;
  double spacing = 0;          ///< the spacing it aimed at
  std::size_t candidates = 0;  ///< tangent-plane candidates before the thinning
};

/// \brief New points on the MLS surface of `cloud`, about a spacing apart.
/// The input's points are projected first; around each, on its tangent
/// plane, candidates on a square pattern of a third of the spacing reach as
/// far as the projected points' mean spacing (or half the spacing, if
/// larger); a Poisson-disk thinning in a fixed spatial order keeps those no
/// closer than 0.85 × spacing to one kept before; and the kept ones are
/// projected. For a count, the spacing follows from the surface's area,
/// estimated as Σ π r₈²/8 over the projected points (r₈ the distance to the
/// 8th nearest), and the thinning's density where it fills in between the
/// input's points, 0.67 points per spacing² (measured on a sphere). Normals
/// as smooth_point_set() gives them. Deterministic.
/// \throws Error for a target that is neither a positive spacing nor a
/// positive count, or that would make over 2e8 candidates.
Resampling resample_point_set(const Point_cloud& cloud, const Resampling_target& target,
                              const Projection_options& options = {});

}  // namespace mlsurf
