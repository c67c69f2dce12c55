#include <mlsurf/error.h>
#include <mlsurf/internal/cell_index.h>
#include <mlsurf/internal/small_ldlt.h>
#include <mlsurf/internal/statistics.h>
#include <mlsurf/internal/threads.h>
#include <mlsurf/internal/zero_set_projection.h>
#include <mlsurf/point_index.h>
#include <mlsurf/projection.h>
#include <mlsurf/scale_estimation.h>

#include <Eigen/Dense>

#include "../fit/target_clones.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace mlsurf {

namespace {

Eigen::Vector3d vec(const Point& p) { return {p.x(), p.y(), p.z()}; }
Eigen::Vector3d vec(const Vector& v) { return {v.x(), v.y(), v.z()}; }
Point point(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Vector vector(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// The projection's weight θ(d) = (1 − d²/h²)⁴ within h: compact, three
// times differentiable, and with no square root (weigh() is its vector form).
double theta(double d2, double h2) {
  const double t = std::max(0.0, 1 - d2 / h2), t2 = t * t;
  return t2 * t2;
}

}  // namespace

struct Mls_projection::State {
  Projection_options options;
  double spacing = 0, h = 0;
  // The points in cells half the support wide, which answer a support query
  // several times faster than the kd-tree; normals in the cells' order.
  std::optional<internal::Cell_index> cells;
  std::vector<Vector> normals;
  std::optional<Mls_implicit_function_3> function;

  const Point& p(std::size_t j) const { return cells->point(j); }

  explicit State(const Projection_options& o) : options(o) {}
  // h = support, and the cells and normals for it.
  void index(const Point_cloud& cloud, double support);
  std::vector<Support_trial> trials;
  double risk(const std::vector<Point>& pilots, double sigma) const;
  void widen_by_risk(const Point_cloud& cloud, double sigma);

  int fitted_degree = 2;  // Levin's, resolved from the options and the noise
  // `leverage`, where given, receives ∂G(0)/∂zₓ at the last step: how much
  // x's own height, were x one of the points, moves its projection.
  Projected_point levin_project(const Point& x, double* leverage = nullptr) const;
  bool pss_step(const Point& x, Projected_point& out, std::vector<std::size_t>& near) const;
  Projected_point project(const Point& x) const;
};

// The neighbours of a Levin projection as offsets from a centre, one array
// per coordinate so that the passes over them vectorise.
struct Neighbourhood {
  std::vector<double> x, y, z, w;
  std::vector<std::size_t> index;
  void resize(std::size_t n) {
    x.resize(n), y.resize(n), z.resize(n), w.resize(n);
  }
  std::size_t size() const { return x.size(); }
};

// θ at offsets from q, into nb.w, and the weighted moments Σθ, Σθp, Σθppᵀ
// (lower triangle: xx, yx, zx, yy, zy, zz) about the centre; with no square
// root or branch, so the pass over every neighbour runs a vector at a time.
MLSURF_TARGET_CLONES void weigh(Neighbourhood& nb, const Eigen::Vector3d& q, double h2, double moments[10]) {
  // Four neighbours at a time in GCC's vector type (two SSE2 registers in
  // the baseline clone, one AVX2 register in the x86-64-v3 one), four lanes
  // of partial sums added in a fixed order at the end: the same moments on
  // any machine. The arrays are padded to a multiple of four with far points
  // of weight 0.
  typedef double v4 __attribute__((vector_size(32)));
  const std::size_t n = nb.size();
  const std::size_t padded = (n + 3) / 4 * 4;
  nb.x.resize(padded, 1e300), nb.y.resize(padded, 1e300), nb.z.resize(padded, 1e300), nb.w.resize(padded, 0);
  const v4 zero = {0, 0, 0, 0}, one = {1, 1, 1, 1};
  const v4 qx = zero + q.x(), qy = zero + q.y(), qz = zero + q.z(), inverse = zero + 1 / h2;
  v4 s0 = zero, sx = zero, sy = zero, sz = zero, sxx = zero, syx = zero, szx = zero, syy = zero, szy = zero,
     szz = zero;
  for (std::size_t j = 0; j < padded; j += 4) {
    v4 x, y, z;
    __builtin_memcpy(&x, nb.x.data() + j, sizeof x);
    __builtin_memcpy(&y, nb.y.data() + j, sizeof y);
    __builtin_memcpy(&z, nb.z.data() + j, sizeof z);
    const v4 dx = x - qx, dy = y - qy, dz = z - qz;
    v4 t = one - (dx * dx + dy * dy + dz * dz) * inverse;
    t = t > zero ? t : zero;
    const v4 t2 = t * t, w = t2 * t2;
    __builtin_memcpy(nb.w.data() + j, &w, sizeof w);
    const v4 wx = w * x, wy = w * y, wz = w * z;
    s0 += w, sx += wx, sy += wy, sz += wz;
    sxx += wx * x, syx += wy * x, szx += wz * x, syy += wy * y, szy += wz * y, szz += wz * z;
  }
  nb.x.resize(n), nb.y.resize(n), nb.z.resize(n), nb.w.resize(n);
  const v4 sums[10] = {s0, sx, sy, sz, sxx, syx, szx, syy, szy, szz};
  for (int k = 0; k < 10; ++k) moments[k] = (sums[k][0] + sums[k][1]) + (sums[k][2] + sums[k][3]);
}

// Levin's polynomial over the plane has the monomials uᵃvᵇ of the plane
// coordinates (u, v) over h, in the order of total degree, then falling
// powers of u: 1; u, v; u², uv, v²; u³, u²v, uv², v³. A lower degree's
// basis is the start of a higher one's.
constexpr int monomial(int a, int b) { return (a + b) * (a + b + 1) / 2 + b; }
constexpr int basis_size(int degree) { return (degree + 1) * (degree + 2) / 2; }

// The plane the polynomial is fitted over: its point q (relative to the
// neighbourhood's centre), its normal n and its axes over h.
struct Height_frame {
  double q[3], n[3], e1[3], e2[3];
};

// The weighted moments over the plane, with z the height above it:
// Σθ uᵃvᵇ for a + b ≤ 2·Degree (`moments`, the normal matrix's entries),
// Σθ z uᵃvᵇ for a + b ≤ Degree (`heights`, its right-hand side); returns how
// many neighbours have a positive weight. Four at a time, as weigh().
template <int Degree>
inline __attribute__((always_inline)) int height_moments(const Neighbourhood& nb, const Height_frame& f,
                                                         double* moments, double* heights) {
  typedef double v4 __attribute__((vector_size(32)));
  constexpr int powers = 2 * Degree + 1, moment_count = basis_size(2 * Degree), height_count = basis_size(Degree);
  const v4 zero = {0, 0, 0, 0}, one = {1, 1, 1, 1};
  v4 sums[moment_count], height_sums[height_count], positive = zero;
  for (v4& m : sums) m = zero;
  for (v4& m : height_sums) m = zero;
  const std::size_t n = nb.size();
  for (std::size_t j = 0; j < n; j += 4) {
    v4 x, y, z, w;
    if (j + 4 <= n) {
      __builtin_memcpy(&x, nb.x.data() + j, sizeof x);
      __builtin_memcpy(&y, nb.y.data() + j, sizeof y);
      __builtin_memcpy(&z, nb.z.data() + j, sizeof z);
      __builtin_memcpy(&w, nb.w.data() + j, sizeof w);
    } else {  // the last few, padded with points of weight 0 at the centre
      x = y = z = w = zero;
      for (std::size_t k = 0; j + k < n; ++k) x[k] = nb.x[j + k], y[k] = nb.y[j + k], z[k] = nb.z[j + k], w[k] = nb.w[j + k];
    }
    const v4 dx = x - f.q[0], dy = y - f.q[1], dz = z - f.q[2];
    const v4 u = dx * f.e1[0] + dy * f.e1[1] + dz * f.e1[2];
    const v4 v = dx * f.e2[0] + dy * f.e2[1] + dz * f.e2[2];
    const v4 height = dx * f.n[0] + dy * f.n[1] + dz * f.n[2];
    positive += w > zero ? one : zero;
    v4 wu[powers], vp[powers];
    wu[0] = w, vp[0] = one;
    for (int k = 1; k < powers; ++k) wu[k] = wu[k - 1] * u, vp[k] = vp[k - 1] * v;
    for (int total = 0; total < powers; ++total)
      for (int b = 0; b <= total; ++b) sums[monomial(total - b, b)] += wu[total - b] * vp[b];
    for (int total = 0; total <= Degree; ++total)
      for (int b = 0; b <= total; ++b) height_sums[monomial(total - b, b)] += height * wu[total - b] * vp[b];
  }
  for (int k = 0; k < moment_count; ++k) moments[k] = (sums[k][0] + sums[k][1]) + (sums[k][2] + sums[k][3]);
  for (int k = 0; k < height_count; ++k)
    heights[k] = (height_sums[k][0] + height_sums[k][1]) + (height_sums[k][2] + height_sums[k][3]);
  return int((positive[0] + positive[1]) + (positive[2] + positive[3]));
}

MLSURF_TARGET_CLONES int height_moments(const Neighbourhood& nb, const Height_frame& f, int degree, double* moments,
                                        double* heights) {
  switch (degree) {
    case 3: return height_moments<3>(nb, f, moments, heights);
    case 2: return height_moments<2>(nb, f, moments, heights);
    case 1: return height_moments<1>(nb, f, moments, heights);
    default: return height_moments<0>(nb, f, moments, heights);
  }
}

// The weighted least-squares polynomial of `Degree` from the moments of
// height_moments() (of that degree or a higher one): G(0) and ∇G(0) in
// scaled coordinates. False where the points cannot carry the degree.
// `inverse00`, where given, receives (M⁻¹)₀₀ of the normal matrix M: a
// height's weight in G(0) per unit of its own weight at u = v = 0.
template <int Degree>
bool fit_heights(const double* moments, const double* heights, int positive, double& g0, double& gu, double& gv,
                 double* inverse00 = nullptr) {
  constexpr int m = basis_size(Degree);
  if (positive < m) return false;
  int a[m], b[m];
  for (int total = 0, i = 0; total <= Degree; ++total)
    for (int k = 0; k <= total; ++k, ++i) a[i] = total - k, b[i] = k;
  Eigen::Matrix<double, m, m> normal_matrix;
  Eigen::Matrix<double, m, 1> rhs;
  for (int i = 0; i < m; ++i) {
    rhs[i] = heights[i];
    for (int j = 0; j <= i; ++j) normal_matrix(i, j) = moments[monomial(a[i] + a[j], b[i] + b[j])];
  }
  internal::Small_ldlt<m> ldlt;
  if (!ldlt.factor(normal_matrix, 1e-10)) return false;
  const Eigen::Matrix<double, m, 1> c = ldlt.solve(rhs);
  g0 = c[0];
  if (inverse00) inverse00[0] = ldlt.solve(Eigen::Matrix<double, m, 1>(Eigen::Matrix<double, m, 1>::Unit(0)))[0];
  gu = gv = 0;
  if constexpr (Degree >= 1) gu = c[1], gv = c[2];
  return true;
}

// Levin's projection of x: each step finds the reference plane for the
// current r by its own fixed-point iteration (weights at q, the weighted
// plane through their centroid, q moved to r's foot on it), fits the
// polynomial over it with the same weights, and moves r to q + G(0)·n; the
// steps repeat until r stays.
Projected_point Mls_projection::State::levin_project(const Point& x, double* leverage) const {
  Projected_point result;
  result.point = x;
  const double h2 = h * h;
  Eigen::Vector3d r = vec(x), n = Eigen::Vector3d::Zero();
  // The neighbours within 1.15 supports of a centre, searched again once r
  // strays a quarter support from it: q lies within the noise of r, and the
  // few points a q farther off would reach carry next to no weight.
  Neighbourhood nb;
  Eigen::Vector3d centre = r;
  const auto gather = [&] {
    centre = r;
    cells->within_radius(point(centre), 1.15 * h, nb.index);
    nb.resize(nb.index.size());
    for (std::size_t j = 0; j < nb.size(); ++j) {
      const Point& pj = p(nb.index[j]);
      nb.x[j] = pj.x() - centre.x(), nb.y[j] = pj.y() - centre.y(), nb.z[j] = pj.z() - centre.z();
    }
  };
  gather();
  // q, relative to centre: the plane's point. r moved along a plane's
  // normal has the same plane (an exact plane makes the projection
  // idempotent), so each step starts from the last step's settled plane,
  // and from r itself at first, after a new gather, or where the warm start
  // finds no plane.
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
  bool settled = false;
  // The plane for r from q's start: false where the points do not span one.
  const auto find_plane = [&](const Eigen::Vector3d& rc) {
    bool planar = false;
    settled = false;
    double offsets[3] = {0, 0, 0};
    for (int plane_step = 0; plane_step < 30; ++plane_step) {
      double m[10];
      weigh(nb, q, h2, m);
      if (!(m[0] > 0)) break;
      const Eigen::Vector3d c = Eigen::Vector3d(m[1], m[2], m[3]) / m[0];
      Eigen::Matrix3d covariance;
      covariance << m[4], m[5], m[6], m[5], m[7], m[8], m[6], m[8], m[9];
      covariance = covariance / m[0] - c * c.transpose();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen;
      eigen.computeDirect(covariance);
      // A plane needs three points that are not on a line.
      if (!(eigen.eigenvalues()(1) > 1e-12 * h2)) break;
      Eigen::Vector3d normal = eigen.eigenvectors().col(0);
      if (n.squaredNorm() == 0) {
        // The first plane's side: the input normals' where there are any.
        if (!normals.empty()) {
          Eigen::Vector3d reference = Eigen::Vector3d::Zero();
          for (std::size_t j = 0; j < nb.size(); ++j)
            if (nb.w[j] > 0) reference += nb.w[j] * vec(normals[nb.index[j]]);
          if (normal.dot(reference) < 0) normal = -normal;
        }
      } else if (normal.dot(n) < 0) {
        normal = -normal;
      }
      n = normal;
      planar = true;
      // q's offset from r along n; the iteration on it converges linearly,
      // so every third offset is Aitken's extrapolation of the last three.
      double t = n.dot(c - rc);
      offsets[plane_step % 3] = t;
      if (plane_step % 3 == 2) {
        const double d1 = offsets[1] - offsets[0], d2 = offsets[2] - offsets[1];
        // Only where the last two steps shrink alike: a jump beyond a few
        // steps' length would leave the neighbourhood.
        if (std::abs(d2 - d1) > 1e-12 * h) {
          const double extrapolated = offsets[2] - d2 * d2 / (d2 - d1);
          if (std::abs(extrapolated - offsets[2]) < 4 * std::abs(d2)) t = extrapolated;
        }
      }
      const Eigen::Vector3d next = rc + t * n;
      const double moved = (next - q).norm();
      q = next;
      // Settled to the steps' tolerance, so that the next step, which
      // starts from it, finds it again.
      if (moved < options.tolerance * h) {
        settled = true;
        break;
      }
    }
    return planar;
  };
  for (int it = 0; it < options.max_iterations; ++it) {
    bool warm = settled;
    if ((r - centre).norm() > 0.25 * h) {
      gather();
      warm = false;
    }
    const Eigen::Vector3d rc = r - centre;
    if (!warm) q = rc;
    bool planar = find_plane(rc);
    if (!planar && warm) {
      q = rc;
      planar = find_plane(rc);
    }
    if (!planar) break;
    // The polynomial over the plane, in the last pass's weights: at q to
    // the plane's tolerance.
    const Eigen::Vector3d e1 = n.unitOrthogonal(), e2 = n.cross(e1);
    Height_frame frame;
    for (int k = 0; k < 3; ++k) frame.q[k] = q[k], frame.n[k] = n[k], frame.e1[k] = e1[k] / h, frame.e2[k] = e2[k] / h;
    double moments[basis_size(6)], heights[basis_size(3)];
    const int positive = height_moments(nb, frame, fitted_degree, moments, heights);
    double g0 = 0, gu = 0, gv = 0, inverse00 = 0;
    double* const inverse = leverage ? &inverse00 : nullptr;
    bool fitted = false;
    for (int degree = fitted_degree; degree >= 0 && !fitted; --degree) {
      switch (degree) {
        case 3: fitted = fit_heights<3>(moments, heights, positive, g0, gu, gv, inverse); break;
        case 2: fitted = fit_heights<2>(moments, heights, positive, g0, gu, gv, inverse); break;
        case 1: fitted = fit_heights<1>(moments, heights, positive, g0, gu, gv, inverse); break;
        default: fitted = fit_heights<0>(moments, heights, positive, g0, gu, gv, inverse); break;
      }
    }
    if (!fitted) break;
    if (leverage) *leverage = theta((vec(x) - centre - q).squaredNorm(), h2) * inverse00;
    const Eigen::Vector3d next = centre + q + g0 * n;
    const double moved = (next - r).norm();
    r = next;
    result.point = point(r);
    result.normal = vector((n - (gu / h) * e1 - (gv / h) * e2).normalized());
    result.iterations = it + 1;
    if (moved < options.tolerance * h) {
      result.converged = true;
      break;
    }
  }
  result.supported = result.converged || result.iterations == options.max_iterations;
  return result;
}

bool Mls_projection::State::pss_step(const Point& x, Projected_point& out, std::vector<std::size_t>& near) const {
  cells->within_radius(x, h, near);
  const Eigen::Vector3d xv = vec(x);
  double total = 0;
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::Zero();
  for (std::size_t j : near) {
    const double w = theta((vec(p(j)) - xv).squaredNorm(), h * h);
    total += w;
    a += w * vec(p(j));
    n += w * vec(normals[j]);
  }
  if (!(total > 0) || !(n.norm() > 0)) return false;
  a /= total;
  n.normalize();
  out.point = point(xv - n.dot(xv - a) * n);
  out.normal = vector(n);
  return true;
}

// Stein's unbiased estimate of the mean squared error of Levin's projection
// at the cloud's own points `pilots`, noise σ along the normal: for a point
// with height z above the true surface, moved by e to its estimate, whose
// height depends on z with slope ∂G(0)/∂z (the leverage), the expected
// squared error is E[e² + 2σ²·leverage − σ²]. Points without a projection
// are left out. Deterministic: each pilot on its own, summed in order.
double Mls_projection::State::risk(const std::vector<Point>& pilots, double sigma) const {
  std::vector<double> terms(pilots.size(), 0);
  std::vector<char> counted(pilots.size(), 0);
  const std::ptrdiff_t n = std::ptrdiff_t(pilots.size());
#pragma omp parallel for schedule(dynamic, 16) num_threads(team_size(options.threads))
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const Point& x = pilots[std::size_t(i)];
    double leverage = 0;
    const Projected_point r = levin_project(x, &leverage);
    if (!r.supported) continue;
    terms[std::size_t(i)] = (r.point - x).squared_length() + 2 * sigma * sigma * leverage - sigma * sigma;
    counted[std::size_t(i)] = 1;
  }
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < pilots.size(); ++i)
    if (counted[i]) sum += terms[i], ++count;
  return count > 0 ? sum / double(count) : HUGE_VAL;
}

// The support rule's h suits detailed shapes (it is the bunny's best); a
// smoother shape averages more noise away under a wider one before the
// fit's bias catches up. So the support widens by 2^(1/4) at a time, up to
// 2×, while Stein's risk estimate on 1000 of the cloud's points, spread in
// the cells' spatial order, falls. It never narrows: below the rule the
// estimate was measured to mislead (at σ = 0.5% of the diagonal it preferred
// 0.8× on fandisk and fertility, where 1× is nearer; doc/smoothing.md).
void Mls_projection::State::widen_by_risk(const Point_cloud& cloud, double sigma) {
  constexpr std::size_t pilot_count = 1000;
  constexpr int rungs = 4;
  std::vector<Point> pilots;
  const std::size_t stride = std::max<std::size_t>(1, cloud.size() / pilot_count);
  for (std::size_t i = 0; i < cloud.size(); i += stride) pilots.push_back(p(i));
  const double rule = h;
  double least = risk(pilots, sigma);
  trials.push_back({rule, least});
  for (int k = 1; k <= rungs; ++k) {
    State wider(options);
    wider.spacing = spacing;
    wider.fitted_degree = fitted_degree;
    wider.index(cloud, rule * std::pow(2.0, k / 4.0));
    const double r = wider.risk(pilots, sigma);
    trials.push_back({wider.h, r});
    if (!(r < least)) break;
    // The wider support's cells serve from here on.
    least = r, h = wider.h, cells = std::move(wider.cells), normals = std::move(wider.normals);
  }
}

Projected_point Mls_projection::State::project(const Point& x) const {
  Projected_point result;
  result.point = x;
  if (function) {
    const Value_and_gradient f = [&](const Point& y, Vector* g) { return function->value_and_gradient(y, g); };
    const Zero_set_projection z = project_onto_zero_set(f, x, options.max_iterations, options.tolerance * h, h);
    result.point = z.point;
    result.iterations = z.steps;
    result.converged = z.converged;
    const Vector g = function->gradient(z.point);
    const double length = std::sqrt(g.squared_length());
    result.supported = length > 0;
    if (result.supported) result.normal = g / length;
    return result;
  }
  if (options.method == Projection_options::Method::levin) return levin_project(x);
  std::vector<std::size_t> near;
  Projected_point step;
  for (int it = 0; it < options.max_iterations; ++it) {
    if (!pss_step(result.point, step, near)) {  // too few points in support
      result.supported = false;
      return result;
    }
    result.supported = true;
    const double moved = std::sqrt((step.point - result.point).squared_length());
    result.point = step.point;
    result.normal = step.normal;
    result.iterations = it + 1;
    if (moved < options.tolerance * h) {
      result.converged = true;
      break;
    }
  }
  return result;
}

Mls_projection::Mls_projection(const Point_cloud& cloud, const Projection_options& options) {
  options.validate();
  if (cloud.size() == 0) throw Error("the projection needs points");
  const bool needs_normals = options.method != Projection_options::Method::levin;
  if (needs_normals && !cloud.has_valid_normals())
    throw Error("the " + options.method_name() +
                " projection needs oriented normals; estimate them first (mlsurf normals, --estimate-normals) or "
                "use --method levin");
  state_ = std::make_unique<State>(options);
  State& s = *state_;
  const Scoped_team_size team(options.threads);
  if (options.method == Projection_options::Method::implicit) {
    s.function.emplace(cloud, options.function);
    s.spacing = s.function->mean_spacing();
    s.h = s.function->support_radius();
    return;
  }
  // The kd-tree serves the scale and the noise only; the cells answer the
  // projection's queries.
  const Point_index index(cloud.points);
  s.spacing = mlsurf::mean_spacing(index);
  if (!(s.spacing > 0)) throw Error("the projection needs points at more than one place");
  const double diagonal = compute_shape_statistics(cloud).diagonal;
  s.h = options.radius.resolve(s.spacing, diagonal);
  const Noise_estimate noise = estimate_noise(index);
  // On noise the support trades the fit's bias, which grows as h² over the
  // shape's curvature, against the noise it leaves, σ·s/h: the least error
  // is at h³ ∝ σ·s·L, L the scale of the shape's features, taken as the
  // diagonal. The factor is the best of the bunny's 100k samples at σ = 0.25%
  // and 0.5% of the diagonal (doc/smoothing.md).
  if (!options.radius_given && noise.is_noise())
    s.h = std::max(s.h, 1.3 * std::cbrt(noise.sigma * s.spacing * diagonal));
  s.fitted_degree = options.degree >= 0 ? options.degree : noise.is_noise() ? 2 : 3;
  s.index(cloud, s.h);
  if (!options.radius_given && noise.is_noise() && options.method == Projection_options::Method::levin)
    s.widen_by_risk(cloud, noise.sigma);
}

void Mls_projection::State::index(const Point_cloud& cloud, double support) {
  h = support;
  cells.emplace(cloud.points, h / 2);
  normals.clear();
  if (cloud.has_normals()) {
    normals.reserve(cloud.size());
    for (std::uint32_t i : cells->order()) normals.push_back(cloud.normals[i]);
  }
}

Mls_projection::~Mls_projection() = default;
Mls_projection::Mls_projection(Mls_projection&&) noexcept = default;
Mls_projection& Mls_projection::operator=(Mls_projection&&) noexcept = default;

Projected_point Mls_projection::project(const Point& x) const { return state_->project(x); }

std::vector<Projected_point> Mls_projection::project(const std::vector<Point>& xs) const {
  std::vector<Projected_point> out(xs.size());
  const std::ptrdiff_t n = std::ptrdiff_t(xs.size());
#pragma omp parallel for schedule(dynamic, 64) num_threads(team_size(state_->options.threads))
  for (std::ptrdiff_t i = 0; i < n; ++i) out[std::size_t(i)] = state_->project(xs[std::size_t(i)]);
  return out;
}

double Mls_projection::radius() const { return state_->h; }
const std::vector<Support_trial>& Mls_projection::support_trials() const { return state_->trials; }
double Mls_projection::mean_spacing() const { return state_->spacing; }
const Projection_options& Mls_projection::options() const { return state_->options; }

}  // namespace mlsurf
