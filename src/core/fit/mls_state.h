// The shared, immutable state of an Mls_implicit_function_3, and the seams
// along which its evaluation is split: the local fit (local_fit.cpp), the far
// field (far_field.cpp), the hole cap (hole_cap.cpp) and the construction
// (mls_construction.cpp).
#pragma once
#include <mlsurf/mls_implicit_function.h>
#include <mlsurf/internal/statistics.h>

#include <mlsurf/internal/candidate_sites.h>
#include <mlsurf/internal/cell_index.h>
#include <mlsurf/internal/site_tile.h>
#include <mlsurf/internal/support_sites.h>
#include <mlsurf/internal/winding_number.h>

#include <functional>
#include <memory>
#include <mutex>
#include <vector>

namespace mlsurf {

struct Mls_implicit_function_3::State {
  Mls_options options;  // Method::automatic resolved
  Cloud_statistics stats;
  Noise_estimate noise;
  double h = 0, support = 0;
  Point_index input;
  std::vector<Vector> normals;
  std::unique_ptr<Constraint_set> constraints;  // rbf, and the constraint method's given set
  mutable std::once_flag constraints_restored;  // constraint method: see constraints()
  // The constraint method's own set is not kept once the sites hold it:
  // constraints() builds it again, the same, on request (own_constraints()).
  bool constraints_on_request = false;
  mutable std::unique_ptr<Constraint_set> rebuilt_constraints;
  double constraint_epsilon = 0;             // the ε the own constraints start from
  std::size_t own_dropped_offsets = 0;       // their dropped_offsets
  std::vector<std::uint32_t> caller_order;   // sorted position -> the caller's index of each point
  // The built-in constraints of the points, sources and ε in the caller's order.
  std::unique_ptr<Constraint_set> own_constraints() const;
  std::unique_ptr<Rbf_interpolant> rbf;         // rbf method only: the fit, everywhere in support
  std::unique_ptr<Mpu_function> mpu;            // mpu method only: the fit, within the support
  // csrbf method only: each site's d holds its coefficient λ (point sites'
  // values are otherwise unused), and the solve's iterations and residual.
  int csrbf_iterations = 0;
  double csrbf_residual = 0;
  std::unique_ptr<internal::Cell_index> site_index;  // the sites' positions, in their order
  internal::Site_array sites;
  static constexpr std::size_t far_field_neighbours = 8;
  static constexpr double prior_fade = 0.5;  // τ: the prior is gone where W ≥ τ·W_ref
  double typical_weight = 0;  // W_ref: median total weight at the input points
  double prior_weight = 0;    // λ₀ = far_field_weight × W_ref
  std::unique_ptr<internal::Winding_number> winding;  // with cap_holes only
  double hole_margin = 0;     // δ: nothing nearer than this to an input point is capped
  bool fill_pockets = true;  // Mls_options::fill_pockets
  double smallest_support = 0;  // of any site
  // τ: the cap's winding number near the data. At ½ (where a Poisson
  // indicator would close a hole) it cut into hound.off's sparse stretches,
  // where the fit is right and w, from rough areas, is not (genus 5, 10 stray
  // components); at ¼ the meshes of the closed samples stay as they were.
  static constexpr double hole_level = 0.25;
  // The pocket fill's level, 1 − τ near the data, falls to 0.6 far from it,
  // where no fit speaks: an unseen concave region of a scan (behind a leg,
  // under a base) is then filled about where the surface around it points,
  // not left as a dent. It stops above the harmonic closure's ½ since w
  // reads high on the solid's side of a gap (1.2 inside a regular sample).
  // The cap's level stays τ: at ½ it cut flat across holes in curved
  // surfaces, which the far field closes along their curvature. The fall
  // runs from half a support radius to one and a half, beyond hound's sparse
  // stretches.
  static constexpr double far_fill_level = 0.4;
  double level_ramp_start = 0, level_ramp_end = 0;  // distances: ½ and 1½ supports
  // The level at distance d from the data (τ for the cap; for the fill, that
  // of 1 − w), and its derivative in d.
  double hole_level_at(double d, bool fill, double* derivative = nullptr) const {
    if (derivative) *derivative = 0;
    if (!fill) return hole_level;
    const double run = level_ramp_end - level_ramp_start, t = (d - level_ramp_start) / run;
    if (derivative && t > 0 && t < 1) *derivative = (far_fill_level - hole_level) / run;
    return t <= 0 ? hole_level : t >= 1 ? far_fill_level : hole_level + t * (far_fill_level - hole_level);
  }
  // The solid's term of the cap, d(τ(d) − o)/τ₀, o the other side's winding
  // number and τ₀ = ¼ its level near the data: d(1 − 4o) there, as steep in
  // o farther out, so that a node deep in the solid (o near 1) is far from
  // the cap's reach and needs no nearest-point search.
  double cap_solid(double d, double outside, bool fill) const {
    return d * (hole_level_at(d, fill) - outside) / hole_level;
  }
  // An upper bound of cap_solid() over every distance from d on (+∞ where it
  // grows without bound). The cap's falls with d; the fill's is convex in d
  // on each piece of τ(d) (τ is linear there), so its largest value lies at
  // an end of a piece.
  double cap_solid_bound(double d, double outside, bool fill) const {
    if (!(outside > (fill ? far_fill_level : hole_level))) return std::numeric_limits<double>::infinity();
    if (!fill) return cap_solid(d, outside, false);
    return std::max({cap_solid(d, outside, fill), cap_solid(std::max(d, level_ramp_start), outside, fill),
                     cap_solid(std::max(d, level_ramp_end), outside, fill)});
  }
  // A site of value 0 is an input point (the built-in constraints, and the
  // point-based methods, whose sites are the points): then the nearest such
  // site in support bounds the distance to the data without a search.
  bool zero_sites_are_points = true;

  const internal::Cell_index& sites_index() const { return *site_index; }
  // Cells of half the support (see Cell_index); Point_index::Search::brute_force
  // scans them all instead.
  void index_sites(const std::vector<Point>& positions);
  void index_sites(std::vector<Point>&& positions);  // sorted in place, not copied
  // The sites' radii from their points' (after index_sites()).
  void set_site_radii(const std::vector<double>& point_radius, double factor);

  State(Point_cloud cloud, const Mls_options& o)
      : options(o), input(std::move(cloud.points), o.neighbour_search), normals(std::move(cloud.normals)) {}
  // The points already sorted and indexed (internal::Sorted_points).
  State(const Point_index& sorted, std::vector<Vector> sorted_normals, const Mls_options& o)
      : options(o), input(sorted), normals(std::move(sorted_normals)) {}

  bool point_sites() const { return options.method != Mls_options::Method::constraint; }

  // --- the local fit (local_fit.cpp)
  // The sites within `radius` of `centre` as candidates.
  void candidates_within(const Point& centre, double radius, internal::Candidate_sites& out) const;
  // Fills `nb` with the candidates within the support of x.
  void gather(const Point& x, const internal::Candidate_sites& candidates, internal::Support_sites& nb) const;
  // The weighted fit at x (or the far field where it is ill-posed).
  double fitted(const Point& x, const internal::Candidate_sites& candidates, internal::Support_sites& nb, Vector* gradient) const;
  // The compactly supported RBF (csrbf.cpp): the coefficients into the
  // sites' d, and f from the sites in support, whose total weight is `total` > 0.
  void solve_csrbf();
  double csrbf_value(const internal::Candidate_sites& candidates, const internal::Support_sites& nb, double total,
                     Vector* gradient) const;
  // APSS's gradient, by central differences over the same candidate sites.
  Vector apss_gradient(const Point& x, const internal::Candidate_sites& candidates) const;

  // --- the far field F (far_field.cpp)
  // F from the kd-tree of the input points.
  double far_field(const Point& x, Vector* gradient) const;
  // The same F from the sites in support where they hold the nearest input
  // points, else from the kd-tree.
  double far_field(const Point& x, const internal::Candidate_sites& candidates, const internal::Support_sites& nb,
                   Vector* gradient) const;

  // --- the hole cap (hole_cap.cpp)

  // The winding-number cap (Mls_options::cap_holes), d the distance to the
  // nearest input point, w the winding number, τ = ¼ its level:
  // - where f < 0, g = max(f, min(d − δ, d(1 − w/τ))): positive only farther
  //   than δ from the data where w < τ, across holes in the sample;
  // - with fill_pockets, where f > 0, g = min(f, −min(d − δ, d(w − (1 − τ(d)))/τ)),
  //   τ(d) = hole_level_at(d, true): negative only farther than δ from the
  //   data where w > 1 − τ(d), the fit's
  //   outside pockets inside the solid (overlapping shells grow them).
  // Elsewhere g = f. g is continuous except on f = 0 where the cap is
  // positive (the fill negative), a removed sheet, and there it keeps that
  // sign on both sides, so no zero crossing and no sign proof of the grid
  // changes (a g of f's sign bounds f's region; one of the cap's sign, the
  // cap's).
  //
  // In two steps, so that a cluster's winding numbers can be summed in one
  // traversal: cap_query() says whether g needs w at x (else g = f), and
  // cap() gives g from it.
  //
  // The kd-tree's nearest point waits for cap(), and most nodes far from the
  // data never need it: there the winding number is that of the side f
  // says, and g = f for any distance beyond the lower bound the sites give
  // (on the 1M-point sample, a million nearest-point searches).
  struct Cap_query {
    double f = 0;
    double d = 0;        // the distance to the nearest input point, or a lower bound of it
    bool exact = false;  // d is the distance, and `offset` x minus that point
    Vector offset;
    Point x;
  };
  bool cap_query(const Point& x, double f, const internal::Support_sites& nb, Cap_query& q) const;
  double cap(const Cap_query& query, double w, const Vector& grad_w, Vector* gradient) const;
  double capped(const Point& x, double f, const internal::Support_sites& nb, Vector* gradient) const;
  // The distance from x to the nearest input point (and x minus it), from
  // the sites in support when they tell; false when they do not.
  bool nearest_point_in_support(const internal::Support_sites& nb, double& d, Vector& offset) const;
  // The same from the kd-tree, anywhere.
  double nearest_point(const Point& x, Vector& offset) const;


  // f(x) from the candidate sites (a superset of those in support, sorted):
  // the fit, capped across holes in the sample.
  double evaluate(const Point& x, const internal::Candidate_sites& candidates, internal::Support_sites& nb,
                  Vector* gradient) const {
    const double value = fitted(x, candidates, nb, gradient);
    return winding ? capped(x, value, nb, gradient) : value;
  }

  // --- sites made on request (sites_on_request.cpp): a part of a run
  // shared between processes holds no index of every site. Each point's
  // sites follow from it, its normal and its ε, so they are made where a
  // query asks, and listed in the order the whole index would give them; a
  // Site_tile indexes those near the part's own bricks.
  bool sites_on_request = false;
  std::vector<double> epsilons;           // constraint method: ε_i per point (0: no offsets), in the fit's order
  std::vector<std::uint32_t> first_site;  // constraint method: each point's first site's index, and the count last
  std::vector<double> point_radius;       // the weight radius per point where the points differ, else empty
  internal::Cell_lattice site_lattice;    // the lattice of the whole index
  double largest_epsilon = 0;
  // The construction's part: each part's ε exchanged, and the lattice.
  void make_sites_on_request(const std::vector<double>& radii, double factor, const Band_sharing& sharing);
  std::size_t made_site_count() const { return first_site.empty() ? input.size() : first_site.back(); }
  // Point i's sites: positions, values and normal references, in index order.
  struct Point_sites {
    Point at[3];
    double d[3];
    std::uint32_t normal_of[3];
    std::size_t count;
  };
  Point_sites sites_of(std::size_t i) const;
  double radius_of(std::size_t point) const { return point_radius.empty() ? h : point_radius[point]; }
  void made_candidates_within(const Point& centre, double radius, internal::Candidate_sites& out) const;
  bool any_made_site_within(const Point& x, double radius) const;
  std::shared_ptr<const internal::Site_tile> made_tile(const std::function<bool(const Point&, double)>& near) const;
  // The candidates within `radius` of `centre`: the tile's where one is
  // given (the query lies in its region), else the whole index's or made.
  void cluster_candidates(const Point& centre, double radius, const internal::Site_tile* tile,
                          internal::Candidate_sites& out) const;

  // --- the construction (mls_construction.cpp)
  // The weight radius of each input point's sites (see Mls_options::adaptive_radius).
  std::vector<double> point_radii() const;
  // Median total weight at the input points: what "fully supported" means here.
  double typical_weight_sum() const;
};

}  // namespace mlsurf
