// mlsurf: MLS implicit functions (constraint MLS and normal-constraint MLS).
#pragma once
#include <mlsurf/band_sharing.h>
#include <mlsurf/constraints.h>
#include <mlsurf/point_cloud.h>
#include <mlsurf/point_index.h>
#include <mlsurf/partition_of_unity.h>
#include <mlsurf/rbf.h>
#include <mlsurf/scale_estimation.h>
#include <mlsurf/types.h>
#include <mlsurf/weights.h>

#include <CGAL/Bbox_3.h>

#include <functional>
#include <memory>
#include <string>
#include <type_traits>

namespace mlsurf {

namespace internal {
struct Site_tile;
struct Sorted_points;
}  // namespace internal

/// \brief Options of Mls_implicit_function_3. Lengths are relative to the
/// data by default, so they need no tuning from one scale to another.
struct Mls_options {
  enum class Method {
    constraint,  ///< fit f(c_j) = d_j over the 3N constraints of Constraint_set
    normal,      ///< Shen, O'Brien, Shewchuk 2004: blend S_k(x) = (x − p_k)·n_k over the N points
    imls,        ///< Kolluri 2005: the weighted mean of S_k(x) (normal MLS at degree 0)
    rimls,       ///< Öztireli, Guennebaud, Gross 2009: IMLS refitted with residual and normal weights
    apss,        ///< Guennebaud, Gross 2007: distance to an algebraic sphere fitted to points and normals
    /// Carr et al. 2001: one global RBF (Rbf_interpolant) through the
    /// constraints of Constraint_set, with greedy centres (`rbf`).
    rbf,
    /// A compactly supported RBF (Ohtake, Belyaev, Seidel 2003, with the
    /// points' tangent planes as local bases): f = Σ wᵢ(x)((x − pᵢ)·nᵢ + λᵢ)
    /// / Σ wᵢ(x) with the weight's Wendland function, λ from the sparse
    /// system f(pⱼ) = 0, so f interpolates every point.
    csrbf,
    /// Ohtake et al. 2003: multi-level partition of unity (Mpu_function),
    /// local quadrics over an octree blended with Wendland weights (`mpu`).
    mpu,
    /// The default: apss where the cloud is noisy (Noise_estimate::is_noise()),
    /// constraint where it is not. On exact samples constraint MLS is the
    /// more accurate; on noisy ones it grows bubbles and handles that APSS,
    /// whose spheres average the scatter, does not (doc/methods.md).
    automatic
  };
  Method method = Method::automatic;
  /// Method::rbf's kernel, accuracy and centre limit.
  Rbf_options rbf;
  /// Method::mpu's tolerance, ball and depth.
  Mpu_options mpu;
  /// Method::csrbf solves (A + μI)λ = −b for this μ (A's diagonal is 1):
  /// f(pⱼ) = −μλⱼ/W(pⱼ) rather than 0, within a few thousandths of a
  /// spacing, and the condition stays bounded where two points nearly
  /// coincide, as in random samples of a million points. On 100k bunny
  /// samples the solve takes 23 conjugate-gradient iterations instead of
  /// 536 at the same Chamfer-L1; 0 interpolates exactly.
  double csrbf_regularisation = 0.01;
  /// Polynomial degree 0, 1 or 2 (1, 4 or 10 basis terms; degree 2 has xy, xz, yz)
  /// of the constraint and normal methods (the others ignore it); −1, the
  /// default, picks the method's own (fitted_degree()):
  /// - constraint: 2. With the default support of 6 spacings, lower degrees
  ///   cannot bend with the surface and shrink it.
  /// - normal: 0, as Shen et al. use. Its sites all lie on the surface, so the
  ///   normal-direction terms of a degree 1 or 2 fit are extrapolated from the
  ///   curvature of the sample alone; on dense samples that grows extra sheets.
  ///   At degree 0 normal MLS is Kolluri's IMLS.
  int degree = -1;
  /// The degree actually fitted: `degree`, or the method's default.
  int fitted_degree() const;
  Weight_function weight;
  /// The weight's radius h. Default 6 × mean spacing: a support ball then
  /// holds about 110 points of a uniform sample: larger radii smooth thin
  /// parts away, smaller ones hold too few points where a scan is sparse
  /// (doc/how-it-works.md, Radius and degree).
  Relative_length radius{Relative_length::Unit::spacing, 6.0};
  /// Grow each site's radius where the sampling is sparse: h_i = h ×
  /// clamp(d₆(p_i) / mean d₆, 1, 3), d₆ the distance to the 6th nearest
  /// neighbour, for samples of uneven density. Dense regions keep h.
  bool adaptive_radius = false;
  /// Where the cloud's scatter is noise (Noise_estimate::is_noise()), the
  /// radius is at least this × its σ, so that a support averages the noise
  /// rather than fitting it (0: the radius as given; doc/scans.md). It
  /// exceeds 6 spacings from about σ = 0.9 spacings up.
  double noise_radius = 7.0;
  /// Initial offset ε of constraint MLS (default 1% of the bounding-box
  /// diagonal, the classic exercise's), before the per-point halving.
  Relative_length epsilon{Relative_length::Unit::diagonal, 0.01};
  /// ...but at most this × the radius h (0: no bound). A fit at a surface
  /// point sees its ±ε offsets only inside its support; on dense samples 1%
  /// of the diagonal is several radii, the fits near the surface see almost
  /// nothing but f = 0 sites and their normal-direction terms float, which
  /// grows bubbles and handles (doc/how-it-works.md). Sparse inputs, where 1% of the
  /// diagonal is already below h/2, are unaffected.
  double max_epsilon_radius = 0.5;
  /// RIMLS: residual weight σ_r (× h), normal weight σ_n (on ‖n_i − ∇f‖,
  /// which lies in 0..2), and at most this many refits (each stops early
  /// once f moves less than 0.001·h). σ_n = 0.5 and a few refits follow the
  /// paper's recommendations; σ_r is taken relative to h so it follows the data.
  double rimls_sigma_r = 0.5;
  double rimls_sigma_n = 0.5;
  int rimls_iterations = 10;
  /// Bound on the per-point halvings of ε.
  int max_halvings = 30;
  /// Weight λ₀ of the far-field prior where no site is in support, relative
  /// to the median total weight at the input points (see the class comment).
  /// 0 gives the textbook fit everywhere.
  double far_field_weight = 0.1;
  /// Cap holes in the sample (unsampled ends, gaps, outliers' stray
  /// fits): where f < 0, f becomes g = max(f, min(d − δ, d·(1 − 4w))), d the
  /// distance to the nearest input point, δ = hole_margin and w the points'
  /// generalised winding number (Barill et al. 2018), about 1 inside a closed
  /// sample and 0 outside. Across a hole the fit carries the surface around
  /// it on by up to a support radius; g closes it where w falls to ¼, about
  /// 0.6 hole radii beyond the rim. g = f wherever f ≥ 0
  /// (but see fill_pockets) or f ≥ d − δ (inside, within about δ/2 of the
  /// surface); elsewhere g keeps f's sign or turns it positive. Holes wider
  /// than the band around the points (about two supports) close too: there
  /// the grid evaluates g beyond the band along its surface across the hole
  /// (build_narrow_band(), doc/how-it-works.md), where the far field's tangent
  /// planes meet or, where they run on, the cap.
  bool cap_holes = true;
  /// With cap_holes, also its mirror image: where f > 0 (the fit says
  /// outside) farther than δ from the data but w > 1 − τ(d), g = min(f,
  /// −min(d − δ, 4d(w − (1 − τ(d))))) turns it negative, τ(d) rising from ¼
  /// within half a support radius of the data to 0.4 beyond one and a half.
  /// It fills the outside pockets that overlapping shells grow inside the
  /// solid, about a support from the data (hound.off's head and jaw), and the
  /// dents a scan's unseen concave regions leave, for a winding-number query
  /// at most nodes outside.
  bool fill_pockets = true;
  /// δ of cap_holes and fill_pockets: no point nearer than this to an input
  /// point is capped (filled) unless f puts it deeper inside (farther
  /// outside) than δ − d.
  Relative_length hole_margin{Relative_length::Unit::spacing, 2.0};
  /// How neighbours are found: kd_tree, CGAL's kd-tree for the nearest
  /// input points (far field, spacing, offsets) and a grid of cells of half
  /// the support for the sites in support (internal/cell_index.h says why);
  /// or brute_force, a scan of every point for both (same function bit for
  /// bit, for showing and testing what the indexes save).
  Point_index::Search neighbour_search = Point_index::Search::kd_tree;

  /// \throws Error on a degree outside 0..2 or another impossible value.
  void validate() const;
  /// Whether the fit's sites can be made near a region alone (a shared
  /// run's part, a tile of the band): for the local fits with the indexed
  /// search; rbf, csrbf and mpu fit one global function, and the
  /// brute-force search scans every point.
  bool sites_split_by_region() const;
  static Method parse_method(const std::string& name);  ///< \throws Error
  static const char* method_name(Method method);
};

/// \brief f: R³ → R, negative inside, zero on the surface, positive outside,
/// built by moving least squares on an oriented point cloud.
///
/// At x, a polynomial P of the chosen degree is fitted to the values d_j at
/// the sites c_j within the support (w > 0) of x, minimising
/// Σ w(‖x − c_j‖)·(P(c_j) − d_j)², and f(x) = P(x). Coordinates are centred
/// on x and scaled by the support radius, and the normal equations are solved
/// by LDLT; where fewer sites than basis terms are in support, or the system's
/// pivot ratio (an estimate of its reciprocal condition) is below 1e-10, the
/// degree drops until the fit is stable (degree 0 always is). This makes f
/// discontinuous, by tiny amounts, where the degree changes; it keeps it
/// finite everywhere.
///
/// The far field F(x) blends the tangent-plane distances (x − p_i)·n_i of
/// the 8 input points nearest to x, with weights that vanish as a point
/// leaves those 8, so F is continuous, has the right sign away from the data,
/// and is defined everywhere, unlike the "large constant" of the classic
/// exercise, which makes holes and phantom shells.
///
/// Where the support holds little weight, a polynomial fitted to a few
/// distant sites extrapolates wildly: that is where plain constraint MLS grows
/// spurious sheets and shells. So the fit carries F as a prior: a Tikhonov
/// term λ‖c − π‖² pulling the fit's coefficients c towards F's own linear
/// polynomial π at x (value F(x), slope ∇F, no curvature), with weight
/// λ = λ₀·(1 − W/(½W_ref))², where W is the
/// total weight at x, W_ref the median of W over the input points and
/// λ₀ = far_field_weight·W_ref. Where W ≥ ½W_ref (everywhere near a
/// well-sampled surface) λ = 0 and the fit is the textbook one, which
/// reproduces polynomials of its degree exactly; towards the edge of the
/// support f goes smoothly to F, and where no site is in support f = F. So f is
/// continuous across the edge of the support.
///
/// With Mls_options::cap_holes (the default), f is then cut off across holes
/// in the sample, where no fit should reach: see there.
///
/// Guarantees:
/// - models CGAL's ImplicitFunction: `FT operator()(const Point&) const`;
/// - cheap to copy (the state is shared, immutable);
/// - every evaluation is const, thread-safe and noexcept, and gives bit-
///   identical results however it is called (one point, a batch, a cluster,
///   any number of threads): neighbours are always summed in index order;
/// - gradient() is the exact derivative of f, including the derivative of the
///   weights (checked against central differences in the tests), wherever the
///   prior is inactive (W ≥ ½W_ref); where it is active, ∇F is approximated by
///   the blended normal; where the hole cap acts, it is the cap's own.
class Mls_implicit_function_3 {
 public:
  using Geom_traits = Epick;
  using FT = Epick::FT;
  using Point = mlsurf::Point;

  /// Built in parallel on OpenMP's default team (omp_set_num_threads limits
  /// it; reconstruct_surface() does so for its `threads` option).
  /// \throws Error when the cloud lacks valid normals or the options are invalid.
  explicit Mls_implicit_function_3(const Point_cloud& cloud, const Mls_options& options = {});

  /// \brief Constraint MLS on a given constraint set (any values: a sampled
  /// field, edited constraints) instead of the one built from `cloud`; the
  /// cloud still gives the far field, the spacing and the radii.
  /// \throws Error as above, or when the set is inconsistent with the cloud.
  Mls_implicit_function_3(const Point_cloud& cloud, Constraint_set constraints, const Mls_options& options);

  /// \brief The same f for one part of a run shared between processes
  /// (Band_sharing; mlsurf-mpi's ranks), each fitting the same cloud: the
  /// offsets' ε are found by the parts, each for its share of the points,
  /// and exchanged; no part indexes every site, but each indexes those near
  /// the grid's bricks it evaluates (sites_near()). Every value equals the
  /// one-process f's bit for bit. For the local methods (constraint MLS,
  /// normal MLS, IMLS, RIMLS, APSS); the global solves (rbf, csrbf, mpu)
  /// and the brute-force search index every site as one process does.
  /// Every part must call it with the same cloud and options.
  Mls_implicit_function_3(const Point_cloud& cloud, const Mls_options& options, const Band_sharing& sharing);

  /// \brief The same f, with the cloud's points already in Hilbert order and
  /// indexed (`sorted`, made by reconstruct_surface()'s clean stage for its
  /// screens), so that neither is made again; `sharing` as above, or null.
  /// A `sorted` of other points, or of another search, is not used.
  Mls_implicit_function_3(const Point_cloud& cloud, const Mls_options& options, const Band_sharing* sharing,
                          std::shared_ptr<const internal::Sorted_points> sorted);

  /// \brief From the points and normals of [first, beyond) read through CGAL
  /// property maps, of any kernel, as CGAL's
  /// `Poisson_reconstruction_function(first, beyond, point_map, normal_map)`
  /// (make_point_cloud() says how they are read).
  /// \throws Error as above, and as make_point_cloud().
  template <class Iterator, class PointMap, class NormalMap>
  Mls_implicit_function_3(Iterator first, Iterator beyond, PointMap point_map, NormalMap normal_map,
                          const Mls_options& options = {})
      : Mls_implicit_function_3(make_point_cloud(first, beyond, point_map, normal_map), options) {}

  FT operator()(const Point& x) const noexcept { return value_and_gradient(x, nullptr); }
  /// f at a point of any other CGAL kernel (Simple_cartesian<double>, ...).
  template <class Other_point, class = std::enable_if_t<!std::is_convertible_v<const Other_point&, Point>>>
  FT operator()(const Other_point& x) const noexcept {
    return (*this)(Point(CGAL::to_double(x.x()), CGAL::to_double(x.y()), CGAL::to_double(x.z())));
  }
  Vector gradient(const Point& x) const noexcept;
  /// f(x); also ∇f(x) into *gradient when it is not null.
  FT value_and_gradient(const Point& x, Vector* gradient) const noexcept;

  /// \brief f at every point of `xs`, with OpenMP over the points
  /// (`threads` = 0: all cores). Equal to operator() bit for bit.
  void evaluate(const std::vector<Point>& xs, std::vector<double>& values, int threads = 0) const;

  /// \brief f (into `values`) and ∇f (into `gradients`; either may be null)
  /// at `n` points that lie close together (a grid brick): the neighbours are
  /// gathered once for the whole cluster. Equal to value_and_gradient() bit
  /// for bit. Serial; call it from parallel code.
  void evaluate_cluster(const Point* xs, std::size_t n, double* values,
                        Vector* gradients = nullptr) const noexcept;

  /// \brief A part of a run shared between processes (the constructor that
  /// takes a Band_sharing): the sites within the support of a region,
  /// `near(x, r)` true wherever x lies within r of it. evaluate_cluster()
  /// with the tile then gives every point of the region the value f has
  /// there, bit for bit, from those sites alone.
  std::shared_ptr<const internal::Site_tile> sites_near(const std::function<bool(const Point&, double)>& near) const;
  /// f at `n` points of the region of `tile` (sites_near()), from its sites.
  void evaluate_cluster(const Point* xs, std::size_t n, double* values, const internal::Site_tile& tile) const noexcept;
  /// True for a part of a shared run: no index of every site; each query
  /// outside a tile makes the sites near it, slower but the same.
  bool sites_on_request() const;

  /// Signed distance to the nearest input point's tangent plane.
  FT far_field(const Point& x) const noexcept;

  CGAL::Bbox_3 bbox() const;
  /// A sphere around the data and the support. CGAL's surface mesher also needs
  /// a point where f < 0; pass the sphere with such a centre yourself where
  /// the bounding box's centre is not inside the shape.
  Epick::Sphere_3 bounding_sphere() const;
  /// A point where f < 0, as CGAL's Poisson_reconstruction_function has: the
  /// deepest of the input points stepped one radius inwards along their
  /// normals (or the point of least f among them). CGAL's surface mesher
  /// wants one for the centre of its bounding sphere.
  Point get_inner_point() const;

  /// \brief How often the normals of neighbours along the surface point
  /// apart: of the pairs of an input point and one of its 8 nearest whose
  /// offset lies within 45° of the point's tangent plane (across a thin part
  /// the offset runs along the normal, and opposite normals are right), the
  /// share with n_i · n_j < 0, over up to 4000 points. About 0 for
  /// consistently oriented normals, about ½ for normals of random signs;
  /// reconstruct_surface() reports it (Reconstruction_report::normal_disagreement).
  double normal_disagreement() const;
  /// The options as used: Method::automatic replaced by the method chosen.
  const Mls_options& options() const;
  double radius() const;          ///< the base radius h, absolute
  /// The cloud's noise as estimated (estimate_noise()), when the method was
  /// automatic or noise_radius is set; zero otherwise.
  const Noise_estimate& noise() const;
  /// The largest support of any site (h_i × weight support factor): no site
  /// farther than this from x influences f(x).
  double support_radius() const;
  /// δ of the hole cap, absolute; 0 when the cap is off (Mls_options::cap_holes).
  double hole_margin() const;
  /// \brief Whether f < 0 at each of `xs`, into `inside` (1 or 0), with OpenMP
  /// over the points (`threads` = 0: all cores); the same signs as
  /// operator(). With the hole cap, f < 0 beyond the support needs the
  /// winding number above the cap's level, so most points far from the data
  /// are settled by it alone (build_narrow_band() asks here beyond the band).
  void negative(const std::vector<Point>& xs, std::vector<char>& inside, int threads = 0) const;
  /// True when no site's support reaches x (its nearest site is at least
  /// support_radius() away): f(x) is then the far field alone, and a zero
  /// there is no surface (see remove_far_field_pockets()).
  bool beyond_support(const Point& x) const;
  double mean_spacing() const;
  double diagonal() const;
  std::size_t site_count() const;  ///< 3N − dropped for constraint MLS, N for normal MLS
  /// The constraint set (constraint and rbf methods), or null (the others).
  /// The constraint method keeps its positions and values only as its sites:
  /// the first call builds its own set again, the same one (as long as the
  /// construction takes), or restores a given set's positions and values.
  const Constraint_set* constraints() const;
  /// Points whose offsets were dropped (constraint and rbf methods; else 0).
  std::size_t dropped_offsets() const;
  /// Method::rbf's global function (else null).
  const Rbf_interpolant* rbf() const;
  /// Method::mpu's blend of local fits (else null).
  const Mpu_function* mpu() const;
  /// Method::csrbf's solve: conjugate-gradient iterations and the relative
  /// residual it reached (0, 0 for the other methods).
  int csrbf_iterations() const;
  double csrbf_residual() const;

 private:
  Mls_implicit_function_3(const Point_cloud& cloud, std::unique_ptr<Constraint_set> given,
                          const Mls_options& options, const Band_sharing* sharing = nullptr,
                          std::shared_ptr<const internal::Sorted_points> sorted = nullptr);
  void evaluate_cluster(const Point* xs, std::size_t n, double* values, Vector* gradients,
                        const internal::Site_tile* tile) const noexcept;
  struct State;
  std::shared_ptr<const State> state_;
};

}  // namespace mlsurf
