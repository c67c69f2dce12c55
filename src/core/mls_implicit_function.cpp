// Mls_implicit_function_3: the local weighted least-squares fit and its gradient.
#include <mlsurf/error.h>
#include <mlsurf/mls_implicit_function.h>
#include <mlsurf/internal/statistics.h>

#include <mlsurf/internal/candidate_sites.h>
#include <mlsurf/internal/cell_index.h>
#include <mlsurf/internal/hilbert_order.h>
#include <mlsurf/internal/small_ldlt.h>
#include <mlsurf/internal/support_sites.h>
#include <mlsurf/internal/winding_number.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <type_traits>

#include <mlsurf/internal/threads.h>

namespace mlsurf {

int Mls_options::fitted_degree() const {
  if (method == Method::imls) return 0;
  if (degree >= 0) return degree;
  return method == Method::constraint ? 2 : 0;
}

void Mls_options::validate() const {
  if (degree < -1 || degree > 2)
    throw Error("degree must be 0, 1 or 2 (or -1 for the method's default), got " + std::to_string(degree));
  if (max_halvings < 0 || max_halvings > 60)
    throw Error("max_halvings must be in 0..60, got " + std::to_string(max_halvings));
  weight.validate();
  if (!(radius.value > 0) || !std::isfinite(radius.value)) throw Error("the radius must be positive");
  if (!(epsilon.value > 0) || !std::isfinite(epsilon.value)) throw Error("epsilon must be positive");
  if (!(max_epsilon_radius >= 0) || !std::isfinite(max_epsilon_radius))
    throw Error("max_epsilon_radius must be zero (no bound) or positive");
  if (!(rimls_sigma_r > 0) || !(rimls_sigma_n > 0) || rimls_iterations < 0 || rimls_iterations > 100)
    throw Error("RIMLS needs sigma_r > 0, sigma_n > 0 and 0..100 iterations");
  if (!(far_field_weight >= 0) || !std::isfinite(far_field_weight))
    throw Error("the far-field weight must be zero or positive");
  if (!(hole_margin.value > 0) || !std::isfinite(hole_margin.value))
    throw Error("the hole margin must be positive");
  if (!(noise_radius >= 0) || !std::isfinite(noise_radius))
    throw Error("the noise radius must be zero (off) or positive");
}

Mls_options::Method Mls_options::parse_method(const std::string& name) {
  if (name == "constraint") return Method::constraint;
  if (name == "normal") return Method::normal;
  if (name == "imls") return Method::imls;
  if (name == "rimls") return Method::rimls;
  if (name == "apss") return Method::apss;
  if (name == "auto") return Method::automatic;
  throw Error("unknown MLS method '" + name + "'; use auto, constraint, normal, imls, rimls or apss");
}

const char* Mls_options::method_name(Method method) {
  switch (method) {
    case Method::constraint: return "constraint";
    case Method::normal: return "normal";
    case Method::imls: return "imls";
    case Method::rimls: return "rimls";
    case Method::apss: return "apss";
    case Method::automatic: return "auto";
  }
  return "?";
}

namespace {

using internal::Candidate_sites;
using internal::Site;
using internal::Support_sites;

template <int N>
Eigen::Matrix<double, N, 1> basis(const double* u) {
  Eigen::Matrix<double, N, 1> b;
  b(0) = 1.0;
  if constexpr (N >= 4) {
    b(1) = u[0], b(2) = u[1], b(3) = u[2];
  }
  if constexpr (N == 10) {
    b(4) = u[0] * u[0], b(5) = u[1] * u[1], b(6) = u[2] * u[2];
    b(7) = u[0] * u[1], b(8) = u[0] * u[2], b(9) = u[1] * u[2];
  }
  return b;
}

// The far-field prior: Tikhonov regularisation of the fit's coefficients
// towards the far field's own linear polynomial at x, π = (F, s∇F, 0…),
// with weight λ. Where the data is thin it damps the slope and curvature a
// few distant sites would otherwise extrapolate from, not just the value.
struct Prior {
  double weight = 0;
  double value = 0;
  Vector_3 gradient = CGAL::NULL_VECTOR;         // ∇F
  Vector_3 weight_gradient = CGAL::NULL_VECTOR;  // ∇λ
};

// The sites' moments and right-hand side (internal::accumulate_moments) at
// the fitted degree; a fit of lower degree reads its own among them.
struct Moments {
  double moments[internal::moment_slots];
  double rhs[10];
};

// Solves the weighted fit with N basis terms; false when it is ill-posed.
template <int N>
bool fit(const Support_sites& nb, const Moments& sums, const Prior& prior, double s, double& value,
         Vector_3* gradient) {
  if (nb.count < std::size_t(N) && N > 1) return false;
  using Matrix = Eigen::Matrix<double, N, N>;
  using Vector = Eigen::Matrix<double, N, 1>;
  // Σ w b bᵀ holds the moments of the products of two basis terms.
  constexpr int exponents[10][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {2, 0, 0},
                                    {0, 2, 0}, {0, 0, 2}, {1, 1, 0}, {1, 0, 1}, {0, 1, 1}};
  const double* moments = sums.moments;
  const double* rhs = sums.rhs;
  Matrix M;
  Vector r;
  for (int i = 0; i < N; ++i) {
    r(i) = rhs[i];
    for (int j = i; j < N; ++j) {
      const int* a = exponents[i];
      const int* b = exponents[j];
      M(i, j) = M(j, i) = moments[internal::monomial_index(a[0] + b[0], a[1] + b[1], a[2] + b[2])];
    }
  }
  Vector target = Vector::Zero();
  if (prior.weight > 0) {
    target(0) = prior.value;
    if constexpr (N >= 4)
      for (int k = 0; k < 3; ++k) target(1 + k) = s * prior.gradient[k];
    M.diagonal().array() += prior.weight;
    r += prior.weight * target;
  }
  // Conditioning estimated from the pivots, min D / max D: Eigen's rcond()
  // runs extra solves that cost a tenth of the whole evaluation.
  internal::Small_ldlt<N> ldlt;
  if (!ldlt.factor(M, 1e-10)) return false;
  const Vector c = ldlt.solve(r);
  if (!std::isfinite(c(0))) return false;
  value = c(0);
  if (!gradient) return true;
  // f(x) = P_x(x), so ∇f = ∇P_x(x) + Q(x), where Q is the fit's own change:
  // M ∂c = Σ b_j (∂w_j e_j + w_j ∂d_j), e_j = d_j − P_x(c_j).
  Eigen::Matrix<double, N, 3> R = Eigen::Matrix<double, N, 3>::Zero();
  for (std::size_t q = 0; q < nb.count; ++q) {
    const double u[3] = {nb.u[0][q], nb.u[1][q], nb.u[2][q]};
    const Vector b = basis<N>(u);
    const double e = nb.d[q] - b.dot(c);
    for (int k = 0; k < 3; ++k)
      R.col(k) += (nb.g[q] * (-u[k] * s) * e + (nb.normals ? nb.w[q] * nb.dd[k][q] : 0.0)) * b;
  }
  if (prior.weight > 0) {
    // ∂/∂x of λ(π − c): ∇λ (π − c) + λ ∂π, with ∂π ≈ (∇F, 0…).
    const Vector residual = target - c;
    for (int k = 0; k < 3; ++k) {
      R.col(k) += prior.weight_gradient[k] * residual;
      R(0, k) += prior.weight * prior.gradient[k];
    }
  }
  const Eigen::Matrix<double, N, 3> X = ldlt.solve(R);
  double g[3];
  for (int k = 0; k < 3; ++k) g[k] = X(0, k) + (N >= 4 ? c(1 + k) / s : 0.0);
  *gradient = Vector_3(g[0], g[1], g[2]);
  return true;
}

}  // namespace

struct Mls_implicit_function_3::State {
  Mls_options options;  // Method::automatic resolved
  Cloud_statistics stats;
  Noise_estimate noise;
  double h = 0, support = 0;
  Point_index input;
  std::vector<Vector_3> normals;
  std::unique_ptr<Constraint_set> constraints;  // constraint method only
  std::unique_ptr<internal::Cell_index> site_index;  // over `sites`, in its order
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
  void index_sites(const std::vector<Point_3>& positions) {
    const bool scan = options.neighbour_search == Point_index::Search::brute_force;
    site_index = std::make_unique<internal::Cell_index>(positions, support / 2, scan);
  }

  State(const Point_cloud& cloud, const Mls_options& o) : options(o), input(cloud.points, o.neighbour_search), normals(cloud.normals) {}

  bool point_sites() const { return options.method != Mls_options::Method::constraint; }

  // The sites within `radius` of `centre` as candidates.
  void candidates_within(const Point_3& centre, double radius, Candidate_sites& out) const {
    thread_local std::vector<std::size_t> indices;
    sites_index().within_radius(centre, radius, indices);
    out.assign(sites, indices);
  }

  // Fills `nb` with the candidates within the support of x.
  void gather(const Point_3& x, const Candidate_sites& candidates, Support_sites& nb) const {
    thread_local std::vector<double> radius;
    radius.resize(candidates.padded() + internal::site_block);
    const double at[3] = {x.x(), x.y(), x.z()};
    const bool wendland = options.weight.kind == Weight_function::Kind::wendland;
    internal::select_in_support(candidates, at, 1.0 / support, point_sites(), wendland, nb, radius.data());
    // The weights in a loop of their own, vectorised for the default (a
    // vector of square roots at a time: scalar, they were a quarter of the
    // gather).
    if (wendland)
      internal::wendland_weights(nb.r2.data(), radius.data(), nb.count, nb.w.data(), nb.g.data());
    else
      for (std::size_t q = 0; q < nb.count; ++q) options.weight.evaluate(nb.r2[q], radius[q], nb.w[q], nb.g[q]);
    nb.pad();
  }

  // The far field: the tangent-plane distances of the k nearest input
  // points, blended with weights (1 − d²/d²_{k+1})² that vanish as a point
  // leaves the k nearest, so F is continuous. One nearest plane alone (the
  // textbook choice) jumps at every Voronoi boundary and has the wrong sign
  // beside sharp edges, where the nearest sample may lie on the other face.
  // The gradient returned is the blend of the normals (the weights' own
  // derivative is left out; documented).
  double far_field(const Point_3& x, Vector_3* gradient) const {
    thread_local std::vector<std::size_t> nn;
    input.k_nearest(x, far_field_neighbours + 1, nn);
    return blend_planes(
        x, nn.size(), [&](std::size_t q) { return input.point(nn[q]); }, [&](std::size_t q) { return normals[nn[q]]; },
        gradient);
  }

  // F from the `count` input points nearest to x, nearest first (point(q)
  // and normal(q) the q-th): the k-th's and farther weigh nothing.
  template <class Point_at, class Normal_at>
  static double blend_planes(const Point_3& x, std::size_t count, Point_at point, Normal_at normal,
                             Vector_3* gradient) {
    const double outer2 = CGAL::squared_distance(x, point(count - 1));
    double sum = 0, weight = 0;
    Vector_3 blend = CGAL::NULL_VECTOR;
    for (std::size_t q = 0; q + 1 < count; ++q) {
      const Point_3 p = point(q);
      const Vector_3 n = normal(q);
      const double t = outer2 > 0 ? 1 - CGAL::squared_distance(x, p) / outer2 : 0, w = t * t;
      sum += w * ((x - p) * n);
      blend = blend + w * n;
      weight += w;
    }
    if (!(weight > 0)) {  // k + 1 equidistant points: take the nearest plane
      if (gradient) *gradient = normal(0);
      return (x - point(0)) * normal(0);
    }
    if (gradient) *gradient = blend / weight;
    return sum / weight;
  }

  // F at x from the sites in support when the k + 1 input points nearest to
  // x are among them: the same F as the kd-tree's (ties in distance aside)
  // without its search, which was a fifth of the evaluation on hound.off,
  // where the prior is on at three evaluations in four. Every input point
  // nearer than the smallest support is a site in support of x, so the
  // k + 1 nearest found there are the nearest overall when the last of them
  // is nearer than that.
  //
  // Only sites nearer than the smallest support count, and nearer still
  // than the (k+1)-th of the thread's previous such search plus the step
  // from it (the nodes of a cluster come in space order): the k + 1 nearest
  // lie within that, so most sites are skipped without an insertion. A hint
  // that turns out too tight (fewer than k + 1 found) is searched again
  // without it, so the result never depends on it.
  double far_field(const Point_3& x, const Candidate_sites& candidates, const Support_sites& nb,
                   Vector_3* gradient) const {
    constexpr std::size_t k = far_field_neighbours;
    thread_local Point_3 last_x;
    thread_local double last_reach = -1;  // ‖p − last_x‖ of the last search's (k+1)-th, or < 0
    double best[k + 1];     // ‖c − x‖² of the nearest input points in support, ascending
    std::size_t at[k + 1];  // and their positions in nb
    const double all = smallest_support * smallest_support;
    double below = all;
    if (last_reach >= 0) {
      const double reach = (last_reach + std::sqrt(CGAL::squared_distance(x, last_x))) * (1 + 1e-9);
      below = std::min(all, reach * reach);
    }
    std::size_t found = 0;
    if (zero_sites_are_points) {
      found = internal::nearest_sites(nb, !point_sites(), k + 1, at, best, below);
      if (found < k + 1 && below < all) found = internal::nearest_sites(nb, !point_sites(), k + 1, at, best, all);
    }
    last_reach = found == k + 1 ? std::sqrt(best[k]) : -1;
    last_x = x;
    if (found < k + 1) return far_field(x, gradient);
    auto site = [&](std::size_t q) { return std::size_t(nb.candidate[at[q]]); };
    return blend_planes(
        x, k + 1, [&](std::size_t q) { return Point_3(candidates.x[site(q)], candidates.y[site(q)], candidates.z[site(q)]); },
        [&](std::size_t q) { return Vector_3(candidates.nx[site(q)], candidates.ny[site(q)], candidates.nz[site(q)]); },
        gradient);
  }

  // f(x) from the candidate sites (a superset of those in support, sorted):
  // the fit, capped across holes in the sample.
  double evaluate(const Point_3& x, const Candidate_sites& candidates, Support_sites& nb,
                  Vector_3* gradient) const {
    const double value = fitted(x, candidates, nb, gradient);
    return winding ? capped(x, value, nb, gradient) : value;
  }

  // The distance from x to the nearest input point, and x minus that point
  // into `offset`, when the sites in support tell: a site of value 0 is an
  // input point (see zero_sites_are_points), and every input point nearer
  // than the smallest support is among the sites in support, so the nearest
  // zero site there, if nearer than that, is the nearest point. Otherwise
  // false, and the distance is at least the smallest support.
  bool nearest_point_in_support(const Support_sites& nb, double& d, Vector_3& offset) const {
    if (!zero_sites_are_points) return false;
    double best = std::numeric_limits<double>::infinity();
    std::size_t at = 0;
    internal::nearest_sites(nb, !point_sites(), 1, &at, &best);
    d = std::sqrt(best);
    if (!(d < smallest_support)) return false;
    offset = -support * Vector_3(nb.u[0][at], nb.u[1][at], nb.u[2][at]);
    return true;
  }
  // The same from the kd-tree, anywhere.
  double nearest_point(const Point_3& x, Vector_3& offset) const {
    offset = x - input.point(input.nearest(x));
    return std::sqrt(offset.squared_length());
  }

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
    Vector_3 offset;
    Point_3 x;
  };
  bool cap_query(const Point_3& x, double f, const Support_sites& nb, Cap_query& q) const {
    if (!(f < 0) && !(fill_pockets && f > 0)) return false;
    q.f = f;
    q.x = x;
    q.exact = nearest_point_in_support(nb, q.d, q.offset);
    if (!q.exact) q.d = zero_sites_are_points ? smallest_support * (1 - 1e-9) : 0;  // a hair below: rounding
    const double h = f > 0 ? -f : f;
    if (!q.exact && !(q.d - hole_margin > h)) q.d = nearest_point(x, q.offset), q.exact = true;
    return q.d - hole_margin > h;  // else within δ of the data: g = f
  }
  double cap(const Cap_query& query, double w, const Vector_3& grad_w, Vector_3* gradient) const {
    const bool fill = query.f > 0;  // the mirror image: work on −f and −g
    const double h = fill ? -query.f : query.f;
    const double outside = fill ? 1 - w : w;  // the winding number of the other side
    // min(d − δ, cap_solid) ≤ cap_solid, so a bound of it over every distance
    // from the lower bound on that keeps g = f is enough.
    if (!query.exact && cap_solid_bound(query.d, outside, fill) <= h) return query.f;
    Cap_query q = query;
    if (!q.exact) q.d = nearest_point(q.x, q.offset);
    const double d = q.d;
    double level_derivative = 0;
    const double level = hole_level_at(d, fill, &level_derivative);
    // of h's sign where outside > τ(d); d·τ(d)/τ₀ at outside = 0
    const double solid = d * (level - outside) / hole_level;
    const double capped = std::min(d - hole_margin, solid);
    if (capped <= h) return q.f;
    if (gradient) {
      const Vector_3 unit = d > 0 ? q.offset / d : CGAL::NULL_VECTOR;
      const Vector_3 grad_outside = fill ? -grad_w : grad_w;
      // ∇(d(τ(d) − o)/τ₀) = ((τ − o + d·τ′)∇d − d∇o)/τ₀
      const double along = (level - outside + d * level_derivative) / hole_level;
      const Vector_3 g = d - hole_margin <= solid ? unit : along * unit - (d / hole_level) * grad_outside;
      *gradient = fill ? -g : g;
    }
    return fill ? -capped : capped;
  }
  double capped(const Point_3& x, double f, const Support_sites& nb, Vector_3* gradient) const {
    Cap_query q;
    if (!cap_query(x, f, nb, q)) return f;
    Vector_3 grad_w;
    const double w = (*winding)(x, gradient ? &grad_w : nullptr);
    return cap(q, w, grad_w, gradient);
  }

  // The weighted fit at x (or the far field where it is ill-posed).
  double fitted(const Point_3& x, const Candidate_sites& candidates, Support_sites& nb, Vector_3* gradient) const {
    gather(x, candidates, nb);
    if (nb.count == 0) return far_field(x, gradient);
    using Method = Mls_options::Method;
    const bool polynomial = options.method != Method::rimls && options.method != Method::apss;
    // The polynomial fits' sums once, at the fitted degree: the total weight
    // W is their first (the same bits as weight_sum()), and a fallback to a
    // lower degree reads its own sums among them.
    Moments sums;
    if (polynomial) internal::accumulate_moments(nb, options.fitted_degree(), sums.moments, sums.rhs);
    const double total = polynomial ? sums.moments[0] : internal::weight_sum(nb);
    // The prior's weight fades from λ₀ at W = 0 to nothing at W = τ·W_ref,
    // so well-supported points get the plain fit (and skip the far field).
    Prior prior;
    const double fade = 1 - total / (prior_fade * typical_weight);
    if (prior_weight > 0 && fade > 0) {
      prior.weight = prior_weight * fade * fade;
      prior.value = far_field(x, candidates, nb, &prior.gradient);
      if (gradient) {
        // ∇λ = −2 λ₀ fade ∇W / (τ W_ref), ∇W = Σ g_j (x − c_j)
        Vector_3 grad_total = CGAL::NULL_VECTOR;
        for (std::size_t q = 0; q < nb.count; ++q)
          grad_total = grad_total - (nb.g[q] * support) * Vector_3(nb.u[0][q], nb.u[1][q], nb.u[2][q]);
        prior.weight_gradient = (-2 * prior_weight * fade / (prior_fade * typical_weight)) * grad_total;
      }
    }
    if (!polynomial) {
      double value = 0, g[3] = {0, 0, 0};
      if (options.method == Method::apss) {
        if (!internal::apss(nb, support, value)) return far_field(x, gradient);
        if (gradient) *gradient = apss_gradient(x, candidates);
      } else {
        value = internal::rimls(nb, support, options.rimls_sigma_r * h, options.rimls_sigma_n,
                                options.rimls_iterations, 1e-3 * h, gradient ? g : nullptr);
        if (gradient) *gradient = Vector_3(g[0], g[1], g[2]);
      }
      // The same fade to the far field as the polynomial fits, as a blend.
      if (prior.weight > 0) {
        value = (total * value + prior.weight * prior.value) / (total + prior.weight);
        if (gradient) *gradient = (total * *gradient + prior.weight * prior.gradient) / (total + prior.weight);
      }
      return value;
    }
    double value = 0;
    switch (options.fitted_degree()) {
      case 2: if (fit<10>(nb, sums, prior, support, value, gradient)) return value; [[fallthrough]];
      case 1: if (fit<4>(nb, sums, prior, support, value, gradient)) return value; [[fallthrough]];
      default: if (fit<1>(nb, sums, prior, support, value, gradient)) return value;
    }
    return far_field(x, gradient);  // all weights vanished numerically
  }

  // APSS has no closed-form gradient here: central differences, step 1e-6·h,
  // over the same candidate sites.
  Vector_3 apss_gradient(const Point_3& x, const Candidate_sites& candidates) const {
    thread_local Support_sites local;
    const double e = 1e-6 * h;
    double g[3];
    for (int k = 0; k < 3; ++k) {
      const Vector_3 step(k == 0 ? e : 0, k == 1 ? e : 0, k == 2 ? e : 0);
      double plus = 0, minus = 0;
      gather(x + step, candidates, local);
      const bool ok_plus = internal::apss(local, support, plus);
      gather(x - step, candidates, local);
      const bool ok_minus = internal::apss(local, support, minus);
      g[k] = ok_plus && ok_minus ? (plus - minus) / (2 * e) : 0;
    }
    return Vector_3(g[0], g[1], g[2]);
  }

  // The weight radius of each input point's sites (see Mls_options::adaptive_radius).
  std::vector<double> point_radii(const Point_cloud& cloud) const {
    std::vector<double> radii(cloud.size(), h);
    if (!options.adaptive_radius || cloud.size() < 7) return radii;
    const std::vector<double> d6 = kth_neighbour_distances(input, 6);  // `input` holds cloud.points
    double mean = 0;
    for (double d : d6) mean += d;
    mean /= double(d6.size());
    if (!(mean > 0)) return radii;
    for (std::size_t i = 0; i < radii.size(); ++i) radii[i] = h * std::clamp(d6[i] / mean, 1.0, 3.0);
    return radii;
  }

  // Median total weight at the input points: what "fully supported" means here.
  double typical_weight_sum() const {
    const std::size_t n = input.size(), stride = std::max<std::size_t>(1, n / 1000);
    std::vector<double> sums((n + stride - 1) / stride);
    const std::ptrdiff_t samples = std::ptrdiff_t(sums.size());
#pragma omp parallel
    {
      Candidate_sites candidates;
      Support_sites nb;
#pragma omp for schedule(static)
      for (std::ptrdiff_t q = 0; q < samples; ++q) {
        const Point_3& p = input.point(std::size_t(q) * stride);
        candidates_within(p, support * (1 + 1e-9), candidates);
        gather(p, candidates, nb);
        sums[std::size_t(q)] = internal::weight_sum(nb);
      }
    }
    std::nth_element(sums.begin(), sums.begin() + long(sums.size() / 2), sums.end());
    return sums[sums.size() / 2];
  }
};

Mls_implicit_function_3::Mls_implicit_function_3(const Point_cloud& cloud, const Mls_options& options)
    : Mls_implicit_function_3(cloud, nullptr, options) {}

Mls_implicit_function_3::Mls_implicit_function_3(const Point_cloud& cloud, Constraint_set constraints,
                                                 const Mls_options& options)
    : Mls_implicit_function_3(cloud, std::make_unique<Constraint_set>(std::move(constraints)), options) {}

namespace {

// `cloud` with its points (and normals) in the given order.
Point_cloud reordered(const Point_cloud& cloud, const std::vector<std::uint32_t>& order) {
  Point_cloud out;
  out.invalid_normals = cloud.invalid_normals;
  out.points.reserve(order.size());
  for (std::uint32_t i : order) out.points.push_back(cloud.points[i]);
  if (cloud.has_normals()) {
    out.normals.reserve(order.size());
    for (std::uint32_t i : order) out.normals.push_back(cloud.normals[i]);
  }
  return out;
}

}  // namespace

// The function works on the input in Hilbert order, so points near in space
// are near in memory: the constraint build and every gather then walk the
// sites with few cache misses (1M-point bunny sample at resolution 256:
// 16.9 s → 11.9 s, most of it in building the constraints). What the caller
// sees is indexed as the caller's cloud: a constraint's source and ε_i.
Mls_implicit_function_3::Mls_implicit_function_3(const Point_cloud& caller_cloud, std::unique_ptr<Constraint_set> given,
                                                 const Mls_options& options) {
  options.validate();
  if (caller_cloud.size() < 2) throw Error("MLS needs at least 2 points");
  for (std::size_t i = 0; i < caller_cloud.size(); ++i) {
    const Point_3& p = caller_cloud.points[i];
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
      throw Error("point " + std::to_string(i) + " has a NaN or infinite coordinate; remove it first");
  }
  if (caller_cloud.size() > std::numeric_limits<std::uint32_t>::max())
    throw Error("MLS takes at most 2^32 - 1 points");
  const bool given_constraints = given != nullptr;  // `given` is moved from below
  // The shape's statistics (bounds, principal axes, duplicates) do not
  // depend on the order: found while the order is (1M points: 0.13 s of 0.4).
  std::vector<std::uint32_t> order;  // sorted position -> caller's index
  Cloud_statistics stats;
  std::exception_ptr failure[2];  // an exception may not leave an OpenMP block
#pragma omp parallel
#pragma omp single
  {
#pragma omp task default(shared)
    try {
      stats = compute_shape_statistics(caller_cloud);
    } catch (...) {
      failure[0] = std::current_exception();
    }
    try {
      order = internal::hilbert_order(caller_cloud.points);  // its tasks share the team
    } catch (...) {
      failure[1] = std::current_exception();
    }
#pragma omp taskwait
  }
  for (const std::exception_ptr& e : failure)
    if (e) std::rethrow_exception(e);
  require_reconstructible(caller_cloud, stats, true, 4);
  const Point_cloud cloud = reordered(caller_cloud, order);
  std::vector<std::uint32_t> position(order.size());  // caller's index -> sorted position
  for (std::uint32_t q = 0; q < order.size(); ++q) position[order[q]] = q;
  auto state = std::make_shared<State>(cloud, options);
  // One search per point gives the spacing and, for the hole cap, the
  // winding number's areas.
  const std::size_t k = options.cap_holes ? internal::Winding_number::area_neighbours : 1;
  const Neighbour_distances distances = neighbour_distances(state->input, k);
  stats.mean_spacing = mlsurf::mean_spacing(distances);
  state->stats = std::move(stats);
  state->h = options.radius.resolve(state->stats.mean_spacing, state->stats.diagonal);
  if (options.method == Mls_options::Method::automatic || options.noise_radius > 0)
    state->noise = estimate_noise(state->input);
  if (options.method == Mls_options::Method::automatic)  // a given constraint set is fitted as such
    state->options.method = state->noise.is_noise() && !given ? Mls_options::Method::apss
                                                              : Mls_options::Method::constraint;
  if (options.noise_radius > 0 && state->noise.is_noise())
    state->h = std::max(state->h, options.noise_radius * state->noise.sigma);
  const std::vector<double> point_radius = state->point_radii(cloud);
  const double factor = options.weight.support_factor();
  state->support = *std::max_element(point_radius.begin(), point_radius.end()) * factor;
  if (state->options.method == Mls_options::Method::constraint) {
    if (given) {
      const Constraint_set& set = *given;
      if (set.values.size() != set.size() || set.sources.size() != set.size() || set.size() == 0)
        throw Error("a constraint set needs one value and one source point per position");
      for (std::uint32_t i : set.sources)
        if (i >= cloud.size()) throw Error("a constraint's source point is not in the cloud");
      state->constraints = std::move(given);
    } else {
      double eps = options.epsilon.resolve(state->stats.mean_spacing, state->stats.diagonal);
      if (options.max_epsilon_radius > 0) eps = std::min(eps, options.max_epsilon_radius * state->h);
      Constraint_set set = build_constraints(cloud, state->input, eps, options.max_halvings);
      for (std::uint32_t& source : set.sources) source = order[source];
      std::vector<double> caller_epsilons(set.epsilons.size());
      for (std::size_t q = 0; q < order.size(); ++q) caller_epsilons[order[q]] = set.epsilons[q];
      set.epsilons = std::move(caller_epsilons);
      state->constraints = std::make_unique<Constraint_set>(std::move(set));
    }
    const Constraint_set& set = *state->constraints;
    state->index_sites(set.positions);
    // In parallel: the reads are scattered (1M points: 0.4 s serial).
    const std::vector<std::uint32_t>& site_order = state->sites_index().order();
    state->sites.resize(set.size());
    const std::ptrdiff_t count = std::ptrdiff_t(set.size());
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t q = 0; q < count; ++q) {
      const std::uint32_t j = site_order[std::size_t(q)];
      const Point_3& p = set.positions[j];
      const std::uint32_t source = position[set.sources[j]];
      const double h = point_radius[source];
      const Vector_3 n = set.values[j] == 0 ? cloud.normals[source] : CGAL::NULL_VECTOR;
      state->sites[std::size_t(q)] = {p.x(), p.y(), p.z(), set.values[j], n.x(), n.y(), n.z(), h, CGAL::square(h * factor)};
    }
  } else {
    if (given) throw Error("a constraint set is only used by the constraint method");
    // Every other method fits the points themselves, with their normals.
    state->index_sites(cloud.points);
    state->sites.reserve(cloud.size());
    for (std::uint32_t j : state->sites_index().order()) {
      const Point_3& p = cloud.points[j];
      const Vector_3& n = cloud.normals[j];
      const double h = point_radius[j];
      state->sites.push_back({p.x(), p.y(), p.z(), 0, n.x(), n.y(), n.z(), h, CGAL::square(h * factor)});
    }
  }
  state->zero_sites_are_points = !given_constraints;
  state->smallest_support = *std::min_element(point_radius.begin(), point_radius.end()) * factor;
  state->typical_weight = state->typical_weight_sum();
  state->prior_weight = options.far_field_weight * state->typical_weight;
  if (options.cap_holes) {
    state->winding = std::make_unique<internal::Winding_number>(cloud.points, state->normals, distances.kth);
    state->hole_margin = options.hole_margin.resolve(state->stats.mean_spacing, state->stats.diagonal);
    state->level_ramp_start = 0.5 * state->support;
    state->level_ramp_end = 1.5 * state->support;
    state->fill_pockets = options.fill_pockets;
  }
  state_ = std::move(state);
}

Mls_implicit_function_3::FT Mls_implicit_function_3::value_and_gradient(const Point_3& x,
                                                                       Vector_3* gradient) const noexcept {
  thread_local Candidate_sites candidates;
  thread_local Support_sites nb;
  // A hair wider than the support, so the exact test in gather() decides.
  state_->candidates_within(x, state_->support * (1 + 1e-9), candidates);
  return state_->evaluate(x, candidates, nb, gradient);
}

Vector_3 Mls_implicit_function_3::gradient(const Point_3& x) const noexcept {
  Vector_3 g;
  value_and_gradient(x, &g);
  return g;
}

void Mls_implicit_function_3::evaluate(const std::vector<Point_3>& xs, std::vector<double>& values,
                                       int threads) const {
  values.resize(xs.size());
  const std::ptrdiff_t n = std::ptrdiff_t(xs.size());
#pragma omp parallel for schedule(dynamic, 64) num_threads(team_size(threads))
  for (std::ptrdiff_t i = 0; i < n; ++i) values[std::size_t(i)] = (*this)(xs[std::size_t(i)]);
}

void Mls_implicit_function_3::evaluate_cluster(const Point_3* xs, std::size_t n, double* values,
                                               Vector_3* gradients) const noexcept {
  if (n == 0) return;
  thread_local std::vector<std::size_t> candidates;
  thread_local Support_sites nb;
  thread_local std::vector<std::uint32_t> order;
  thread_local std::vector<unsigned char> octants;
  // One search for the cluster's bounding ball, copied into one array per
  // field; then a part of 16 nodes or more is split by the octants of its
  // bounding box, each octant keeping of the part's candidates those within
  // its own reach, until the parts are small (a brick: 512, 64, then 8
  // nodes), so each node tests the sites near its part only.
  order.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) order[i] = i;
  // Centre of the bounding box of xs[order[begin..end)], and the radius that
  // reaches every site in support of one of them.
  const double support = state_->support;
  auto reach = [&](std::size_t begin, std::size_t end, Point_3& centre) {
    CGAL::Bbox_3 box;  // empty: the first point sets it
    for (std::size_t q = begin; q < end; ++q) box += xs[order[q]].bbox();
    centre = Point_3((box.xmin() + box.xmax()) / 2, (box.ymin() + box.ymax()) / 2, (box.zmin() + box.zmax()) / 2);
    double spread2 = 0;
    for (std::size_t q = begin; q < end; ++q) spread2 = std::max(spread2, CGAL::squared_distance(centre, xs[order[q]]));
    return (support + std::sqrt(spread2)) * (1 + 1e-9);  // a hair wider: gather() decides exactly
  };
  Point_3 centre;
  const double radius = reach(0, n, centre);
  state_->sites_index().within_radius(centre, radius, candidates);
  // The nodes whose cap needs the winding number wait for it, so that one
  // traversal of its tree serves them all (Winding_number::evaluate).
  thread_local std::vector<State::Cap_query> waiting;
  thread_local std::vector<std::uint32_t> waiting_nodes;
  waiting.clear(), waiting_nodes.clear();
  auto evaluate_one = [&](std::size_t i, const Candidate_sites& list) {
    Vector_3* gradient = gradients ? gradients + i : nullptr;
    const double v = state_->fitted(xs[i], list, nb, gradient);
    State::Cap_query q;
    if (state_->winding && state_->cap_query(xs[i], v, nb, q)) {
      waiting.push_back(q);
      waiting_nodes.push_back(std::uint32_t(i));
    } else if (values) {
      values[i] = v;
    }
  };
  constexpr int max_depth = 8;  // parts of equal nodes do not split
  thread_local std::vector<Candidate_sites> levels(max_depth + 1);
  levels[0].assign(state_->sites, candidates);
  auto split = [&](auto& self, std::size_t begin, std::size_t end, const Point_3& c, int depth) -> void {
    const Candidate_sites& list = levels[std::size_t(depth)];
    if (end - begin < 16 || depth == max_depth) {
      for (std::size_t q = begin; q < end; ++q) evaluate_one(order[q], list);
      return;
    }
    for (std::size_t q = begin; q < end; ++q) {
      const Point_3& x = xs[order[q]];
      octants[order[q]] = (x.x() > c.x()) | (x.y() > c.y()) << 1 | (x.z() > c.z()) << 2;
    }
    std::stable_sort(order.begin() + std::ptrdiff_t(begin), order.begin() + std::ptrdiff_t(end),
                     [&](std::uint32_t a, std::uint32_t b) { return octants[a] < octants[b]; });
    for (std::size_t part = begin; part < end;) {
      std::size_t part_end = part;
      while (part_end < end && octants[order[part_end]] == octants[order[part]]) ++part_end;
      Point_3 part_centre;
      const double reach2 = CGAL::square(reach(part, part_end, part_centre));
      const double at[3] = {part_centre.x(), part_centre.y(), part_centre.z()};
      // In index order, as the fits sum.
      internal::select_candidates(list, at, reach2, levels[std::size_t(depth) + 1]);
      self(self, part, part_end, part_centre, depth + 1);
      part = part_end;
    }
  };
  octants.resize(n);
  split(split, 0, n, centre, 0);
  if (waiting.empty()) return;
  thread_local std::vector<Point_3> at;
  thread_local std::vector<double> w;
  thread_local std::vector<Vector_3> grad_w;
  at.clear();
  for (std::uint32_t i : waiting_nodes) at.push_back(xs[i]);
  w.resize(at.size()), grad_w.resize(at.size());
  state_->winding->evaluate(at.data(), at.size(), w.data(), gradients ? grad_w.data() : nullptr);
  for (std::size_t k = 0; k < waiting.size(); ++k) {
    const std::uint32_t i = waiting_nodes[k];
    const double v = state_->cap(waiting[k], w[k], grad_w[k], gradients ? gradients + i : nullptr);
    if (values) values[i] = v;
  }
}

Mls_implicit_function_3::FT Mls_implicit_function_3::far_field(const Point_3& x) const noexcept {
  return state_->far_field(x, nullptr);
}

CGAL::Bbox_3 Mls_implicit_function_3::bbox() const { return state_->stats.bbox; }

Kernel::Sphere_3 Mls_implicit_function_3::bounding_sphere() const {
  const CGAL::Bbox_3& b = state_->stats.bbox;
  const Point_3 centre((b.xmin() + b.xmax()) / 2, (b.ymin() + b.ymax()) / 2, (b.zmin() + b.zmax()) / 2);
  const double r = state_->stats.diagonal / 2 + 2 * state_->support;
  return Kernel::Sphere_3(centre, r * r);
}

Point_3 Mls_implicit_function_3::get_inner_point() const {
  const State& s = *state_;
  const std::size_t n = s.input.size(), stride = std::max<std::size_t>(1, n / 1000);
  Point_3 best = s.input.point(0);
  double least = HUGE_VAL;
  for (std::size_t i = 0; i < n; i += stride) {
    const Point_3 x = s.input.point(i) - s.h * s.normals[i];
    const double f = (*this)(x);
    if (f < least) least = f, best = x;
  }
  return best;
}

const Mls_options& Mls_implicit_function_3::options() const { return state_->options; }
double Mls_implicit_function_3::radius() const { return state_->h; }
const Noise_estimate& Mls_implicit_function_3::noise() const { return state_->noise; }

double Mls_implicit_function_3::normal_disagreement() const {
  const State& s = *state_;
  const std::size_t n = s.input.size(), stride = std::max<std::size_t>(1, n / 4000);
  std::size_t pairs = 0, opposed = 0;
  std::vector<std::size_t> near;
  for (std::size_t i = 0; i < n; i += stride) {
    const Point_3& p = s.input.point(i);
    s.input.k_nearest(p, 9, near);  // the point itself among them
    for (std::size_t j : near) {
      const Vector_3 e = s.input.point(j) - p;
      const double length2 = e.squared_length(), across = s.normals[i] * e;
      if (j == i || length2 == 0 || across * across > 0.5 * length2) continue;
      ++pairs;
      opposed += s.normals[i] * s.normals[j] < 0;
    }
  }
  return pairs ? double(opposed) / double(pairs) : 0.0;
}
double Mls_implicit_function_3::support_radius() const { return state_->support; }
double Mls_implicit_function_3::hole_margin() const { return state_->winding ? state_->hole_margin : 0.0; }
void Mls_implicit_function_3::negative(const std::vector<Point_3>& xs, std::vector<char>& inside, int threads) const {
  inside.assign(xs.size(), 0);
  constexpr std::size_t chunk = 64;  // nearby queries share the winding tree's traversal
  const std::ptrdiff_t chunks = std::ptrdiff_t((xs.size() + chunk - 1) / chunk);
  // Beyond the support f < 0 only where w > τ (the cap makes f > 0 wherever
  // w < τ, and the pocket fill needs w > 1 − τ(d) ≥ 0.6).
  const bool settle_by_w = state_->winding != nullptr;
#pragma omp parallel num_threads(team_size(threads))
  {
    double w[chunk];
#pragma omp for schedule(dynamic, 1)
    for (std::ptrdiff_t c = 0; c < chunks; ++c) {
      const std::size_t begin = std::size_t(c) * chunk, n = std::min(chunk, xs.size() - begin);
      if (settle_by_w) state_->winding->evaluate(xs.data() + begin, n, w, nullptr);
      for (std::size_t i = begin; i < begin + n; ++i) {
        const bool maybe = !settle_by_w || w[i - begin] > State::hole_level || !beyond_support(xs[i]);
        inside[i] = maybe && (*this)(xs[i]) < 0;
      }
    }
  }
}

bool Mls_implicit_function_3::beyond_support(const Point_3& x) const {
  return !state_->sites_index().any_within(x, state_->support);
}
double Mls_implicit_function_3::mean_spacing() const { return state_->stats.mean_spacing; }
double Mls_implicit_function_3::diagonal() const { return state_->stats.diagonal; }
std::size_t Mls_implicit_function_3::site_count() const { return state_->sites.size(); }
const Constraint_set* Mls_implicit_function_3::constraints() const { return state_->constraints.get(); }

}  // namespace mlsurf
