// Winding-number normal consistency (winding_consistency.h).
#include <mlsurf/internal/winding_consistency.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace mlsurf::internal {

namespace {

constexpr std::uint32_t leaf_size = 16;
// A node counts as one source beyond β × its radius: its first-order term
// then errs by about (radius/distance)², a quarter at most, on a sum whose
// direction alone is used.
constexpr double beta = 2.0;

// The kernels, d = target − source.
inline double kernel_a(const double d[3], const double m[3], double r2) {  // (y − x)·μ/‖·‖³
  return -(d[0] * m[0] + d[1] * m[1] + d[2] * m[2]) / (r2 * std::sqrt(r2));
}
inline void kernel_at(const double d[3], double s, double r2, double out[3]) {  // s (y − x)/‖·‖³
  const double f = s / (r2 * std::sqrt(r2));
  out[0] += f * d[0], out[1] += f * d[1], out[2] += f * d[2];
}
inline void kernel_g(const double d[3], const double m[3], double r2, double out[3]) {  // −∇ₓ of kernel_a
  const double r3 = r2 * std::sqrt(r2), along = 3 * (d[0] * m[0] + d[1] * m[1] + d[2] * m[2]) / (r3 * r2);
  for (int k = 0; k < 3; ++k) out[k] += m[k] / r3 - along * d[k];
}

}  // namespace

Winding_consistency_sums::Winding_consistency_sums(const std::vector<Point>& points) {
  order_.resize(points.size());
  std::iota(order_.begin(), order_.end(), 0u);
  if (!points.empty()) build(0, std::uint32_t(points.size()), points);
  x_.resize(points.size()), y_.resize(points.size()), z_.resize(points.size());
  for (std::size_t q = 0; q < points.size(); ++q) {
    const Point& p = points[order_[q]];
    x_[q] = p.x(), y_[q] = p.y(), z_[q] = p.z();
  }
}

// Pre-order, so a node's children come after it in nodes_.
std::int32_t Winding_consistency_sums::build(std::uint32_t begin, std::uint32_t end, const std::vector<Point>& points) {
  const std::int32_t id = std::int32_t(nodes_.size());
  nodes_.emplace_back();
  double lo[3], hi[3], centre[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k) lo[k] = hi[k] = points[order_[begin]][k];
  for (std::uint32_t q = begin; q < end; ++q)
    for (int k = 0; k < 3; ++k) {
      const double v = points[order_[q]][k];
      centre[k] += v, lo[k] = std::min(lo[k], v), hi[k] = std::max(hi[k], v);
    }
  double radius2 = 0;
  for (int k = 0; k < 3; ++k) centre[k] /= double(end - begin);
  for (std::uint32_t q = begin; q < end; ++q) {
    double r2 = 0;
    for (int k = 0; k < 3; ++k) r2 += (points[order_[q]][k] - centre[k]) * (points[order_[q]][k] - centre[k]);
    radius2 = std::max(radius2, r2);
  }
  Node node;
  for (int k = 0; k < 3; ++k) node.centre[k] = centre[k];
  node.radius = std::sqrt(radius2);
  node.begin = begin, node.end = end;
  if (end - begin > leaf_size) {
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (hi[k] - lo[k] > hi[axis] - lo[axis]) axis = k;
    const std::uint32_t middle = begin + (end - begin) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + middle, order_.begin() + end,
                     [&](std::uint32_t a, std::uint32_t b) {
                       return points[a][axis] < points[b][axis] || (points[a][axis] == points[b][axis] && a < b);
                     });
    node.left = build(begin, middle, points);
    node.right = build(middle, end, points);
  }
  nodes_[std::size_t(id)] = node;
  return id;
}

void Winding_consistency_sums::sum(Sum kind, const std::vector<double>& sources, double width,
                                   std::vector<double>& out) const {
  const std::size_t n = order_.size(), in_dim = kind == Sum::at ? 1 : 3, out_dim = kind == Sum::a ? 1 : 3;
  // Each node's total source, children before parents (they follow them).
  std::vector<double> total(nodes_.size() * in_dim, 0.0);
  for (std::size_t id = nodes_.size(); id-- > 0;) {
    const Node& node = nodes_[id];
    double* t = &total[id * in_dim];
    if (node.left < 0) {
      for (std::uint32_t q = node.begin; q < node.end; ++q)
        for (std::size_t k = 0; k < in_dim; ++k) t[k] += sources[q * in_dim + k];
    } else {
      for (std::size_t k = 0; k < in_dim; ++k)
        t[k] = total[std::size_t(node.left) * in_dim + k] + total[std::size_t(node.right) * in_dim + k];
    }
  }
  out.assign(n * out_dim, 0.0);
  const double width2 = width * width;
  const std::ptrdiff_t count = std::ptrdiff_t(n);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t target = 0; target < count; ++target) {
    const double x[3] = {x_[std::size_t(target)], y_[std::size_t(target)], z_[std::size_t(target)]};
    double result[3] = {0, 0, 0};
    auto add = [&](const double d[3], const double* source, double r2) {
      if (kind == Sum::a) result[0] += kernel_a(d, source, r2);
      else if (kind == Sum::at) kernel_at(d, *source, r2, result);
      else kernel_g(d, source, r2, result);
    };
    std::int32_t stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& node = nodes_[std::size_t(stack[--top])];
      const double d[3] = {x[0] - node.centre[0], x[1] - node.centre[1], x[2] - node.centre[2]};
      const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2], r = std::sqrt(r2);
      if (r > beta * node.radius && r - node.radius >= width) {
        add(d, &total[std::size_t(&node - nodes_.data()) * in_dim], r2);
      } else if (node.left < 0) {
        for (std::uint32_t q = node.begin; q < node.end; ++q) {
          const double e[3] = {x[0] - x_[q], x[1] - y_[q], x[2] - z_[q]};
          const double s2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
          if (s2 >= width2 && s2 > 0) add(e, &sources[q * in_dim], s2);
        }
      } else {
        stack[top++] = node.right;
        stack[top++] = node.left;
      }
    }
    for (std::size_t k = 0; k < out_dim; ++k) out[std::size_t(target) * out_dim + k] = result[k];
  }
}

// The dipoles μ as sources in tree order, three doubles each.
std::vector<double> Winding_consistency_sums::dipole_sources(const std::vector<Vector>& mu) const {
  std::vector<double> sources(3 * size());
  for (std::size_t q = 0; q < size(); ++q)
    for (int k = 0; k < 3; ++k) sources[3 * q + std::size_t(k)] = mu[order_[q]][k];
  return sources;
}

void Winding_consistency_sums::apply_a(const std::vector<Vector>& mu, double width, std::vector<double>& out) const {
  const std::size_t n = size();
  std::vector<double> sums;
  sum(Sum::a, dipole_sources(mu), width, sums);
  out.resize(n);
  for (std::size_t q = 0; q < n; ++q) out[order_[q]] = sums[q];
}

void Winding_consistency_sums::apply_at(const std::vector<double>& s, double width, std::vector<Vector>& out) const {
  const std::size_t n = size();
  std::vector<double> sources(n), sums;
  for (std::size_t q = 0; q < n; ++q) sources[q] = s[order_[q]];
  sum(Sum::at, sources, width, sums);
  out.resize(n);
  for (std::size_t q = 0; q < n; ++q) out[order_[q]] = Vector(sums[3 * q], sums[3 * q + 1], sums[3 * q + 2]);
}

void Winding_consistency_sums::apply_g(const std::vector<Vector>& mu, double width, std::vector<Vector>& out) const {
  const std::size_t n = size();
  std::vector<double> sums;
  sum(Sum::g, dipole_sources(mu), width, sums);
  out.resize(n);
  for (std::size_t q = 0; q < n; ++q) out[order_[q]] = Vector(sums[3 * q], sums[3 * q + 1], sums[3 * q + 2]);
}

namespace {

// Σ_j over every other point beyond the cut, d = p_i − p_j.
template <class Add>
void all_pairs(const std::vector<Point>& points, double width, Add add) {
  for (std::size_t i = 0; i < points.size(); ++i)
    for (std::size_t j = 0; j < points.size(); ++j) {
      const double d[3] = {points[i].x() - points[j].x(), points[i].y() - points[j].y(), points[i].z() - points[j].z()};
      const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
      if (r2 >= width * width && r2 > 0) add(i, j, d, r2);
    }
}

}  // namespace

void Winding_consistency_sums::brute_force_a(const std::vector<Point>& points, const std::vector<Vector>& mu,
                                             double width, std::vector<double>& out) {
  out.assign(points.size(), 0.0);
  all_pairs(points, width, [&](std::size_t i, std::size_t j, const double* d, double r2) {
    const double m[3] = {mu[j].x(), mu[j].y(), mu[j].z()};
    out[i] += kernel_a(d, m, r2);
  });
}

void Winding_consistency_sums::brute_force_at(const std::vector<Point>& points, const std::vector<double>& s,
                                              double width, std::vector<Vector>& out) {
  std::vector<double> sums(3 * points.size(), 0.0);
  all_pairs(points, width, [&](std::size_t i, std::size_t j, const double* d, double r2) {
    kernel_at(d, s[j], r2, &sums[3 * i]);
  });
  out.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) out[i] = Vector(sums[3 * i], sums[3 * i + 1], sums[3 * i + 2]);
}

void Winding_consistency_sums::brute_force_g(const std::vector<Point>& points, const std::vector<Vector>& mu,
                                             double width, std::vector<Vector>& out) {
  std::vector<double> sums(3 * points.size(), 0.0);
  all_pairs(points, width, [&](std::size_t i, std::size_t j, const double* d, double r2) {
    const double m[3] = {mu[j].x(), mu[j].y(), mu[j].z()};
    kernel_g(d, m, r2, &sums[3 * i]);
  });
  out.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) out[i] = Vector(sums[3 * i], sums[3 * i + 1], sums[3 * i + 2]);
}

std::vector<Vector> winding_consistency_normals(const std::vector<Point>& points, double width_min,
                                                double width_max, int iterations,
                                                const std::function<bool(double)>& progress) {
  const std::size_t n = points.size();
  const Winding_consistency_sums sums(points);
  std::vector<Vector> mu(n, CGAL::NULL_VECTOR), r, g;
  std::vector<double> a_mu, s(n), a_r;
  for (int it = 0; it < iterations; ++it) {
    const double t = iterations > 1 ? double(iterations - 1 - it) / double(iterations - 1) : 1.0;
    const double width = width_min + t * (width_max - width_min);
    // A steepest-descent step of ‖Aμ − ½‖²: r = Aᵀ(½ − Aμ), α = ‖r‖²/‖Ar‖².
    sums.apply_a(mu, width, a_mu);
    for (std::size_t i = 0; i < n; ++i) s[i] = 0.5 - a_mu[i];
    sums.apply_at(s, width, r);
    sums.apply_a(r, width, a_r);
    double rr = 0, arar = 0;
    for (std::size_t i = 0; i < n; ++i) rr += r[i].squared_length(), arar += a_r[i] * a_r[i];
    const double alpha = arar > 0 ? rr / arar : 0.0;
    for (std::size_t i = 0; i < n; ++i) mu[i] = mu[i] + alpha * r[i];
    // The consistency step: each μ_i along −∇w at p_i, its length kept.
    sums.apply_g(mu, width, g);
    for (std::size_t i = 0; i < n; ++i) {
      const double length = std::sqrt(g[i].squared_length());
      if (length > 0) mu[i] = (std::sqrt(mu[i].squared_length()) / length) * g[i];
    }
    if (progress && !progress(double(it + 1) / double(iterations))) return {};
  }
  std::vector<Vector> normals(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double length = std::sqrt(g.empty() ? 0.0 : g[i].squared_length());
    normals[i] = length > 0 ? g[i] / length : Vector(0, 0, 1);
  }
  return normals;
}

}  // namespace mlsurf::internal
