// The generalised winding number of an oriented point cloud (winding_number.h).
#include "winding_number.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace mlsurf::internal {

namespace {
constexpr std::uint32_t leaf_size = 16;
// A node is far beyond β × its radius: on hound.off |error| 0.016 median and
// 0.07 at the 99th percentile against the plain sum, 1 µs a query.
constexpr double beta = 1.5;
constexpr double pi = 3.14159265358979323846;
constexpr double inv_4pi = 0.25 / pi;
}  // namespace

Winding_number::Winding_number(const std::vector<Point_3>& points, const std::vector<Vector_3>& normals,
                               const std::vector<double>& kth_distances) {
  const std::size_t n = points.size();
  // a_i = π r²/k, r the distance to the k-th neighbour (fewer in a tiny cloud).
  std::vector<double> areas = kth_distances;
  const double neighbours = double(std::max<std::size_t>(1, std::min(area_neighbours, n - 1)));
  for (double& a : areas) a = pi * a * a / neighbours;
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  nodes_.resize(subtree_nodes(std::uint32_t(n)));
  const Oriented_areas in{points, normals, areas};
#pragma omp parallel
#pragma omp single
  build(0, 0, std::uint32_t(n), order, in, 0);
  px_.resize(n), py_.resize(n), pz_.resize(n), anx_.resize(n), any_.resize(n), anz_.resize(n), soft2_.resize(n);
  for (std::size_t q = 0; q < n; ++q) {
    const std::uint32_t i = order[q];
    const double a = areas[i];
    px_[q] = points[i].x(), py_[q] = points[i].y(), pz_[q] = points[i].z();
    anx_[q] = a * normals[i].x(), any_[q] = a * normals[i].y(), anz_[q] = a * normals[i].z();
    soft2_[q] = a / pi;
  }
}

// The tree's shape depends on the count alone (median splits), so each
// subtree's place in nodes_ is known before it is built and the subtrees can
// be built in parallel into the same layout as a serial depth-first build.
std::uint32_t Winding_number::subtree_nodes(std::uint32_t count) {
  return count <= leaf_size ? 1 : 1 + subtree_nodes(count / 2) + subtree_nodes(count - count / 2);
}

void Winding_number::build(std::int32_t id, std::uint32_t begin, std::uint32_t end, std::vector<std::uint32_t>& order,
                           const Oriented_areas& in, int depth) {
  Node node;
  double area = 0, centre[3] = {0, 0, 0}, lo[3], hi[3];
  for (int k = 0; k < 3; ++k) lo[k] = hi[k] = in.points[order[begin]][k], node.dipole[k] = 0;
  for (std::uint32_t q = begin; q < end; ++q) {
    const std::uint32_t i = order[q];
    const Point_3& p = in.points[i];
    area += in.areas[i];
    for (int k = 0; k < 3; ++k) {
      centre[k] += in.areas[i] * p[k];
      node.dipole[k] += in.areas[i] * in.normals[i][k];
      lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
    }
  }
  for (int k = 0; k < 3; ++k) node.centre[k] = area > 0 ? centre[k] / area : (lo[k] + hi[k]) / 2;
  // About the centre: the points' radius and the moment Σ a_i n_i (p_i − c)ᵀ.
  double radius2 = 0;
  for (double& m : node.moment) m = 0;
  for (std::uint32_t q = begin; q < end; ++q) {
    const std::uint32_t i = order[q];
    double t[3], r2 = 0;
    for (int k = 0; k < 3; ++k) t[k] = in.points[i][k] - node.centre[k], r2 += t[k] * t[k];
    radius2 = std::max(radius2, r2);
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) node.moment[3 * j + k] += in.areas[i] * in.normals[i][j] * t[k];
  }
  node.radius2 = beta * beta * radius2;
  node.begin = begin, node.end = end;
  if (end - begin > leaf_size) {
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (hi[k] - lo[k] > hi[axis] - lo[axis]) axis = k;
    const std::uint32_t mid = begin + (end - begin) / 2;
    std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                     [&](std::uint32_t a, std::uint32_t b) { return in.points[a][axis] < in.points[b][axis]; });
    node.left = id + 1;
    node.right = id + 1 + std::int32_t(subtree_nodes(mid - begin));
    // Tasks down to 2^6 subtrees: enough to keep a few cores busy, few
    // enough that a task's work dwarfs its cost.
#pragma omp task if (depth < 6) default(shared)
    build(node.left, begin, mid, order, in, depth + 1);
    build(node.right, mid, end, order, in, depth + 1);
#pragma omp taskwait
  }
  nodes_[std::size_t(id)] = node;
}

void Winding_number::evaluate(const Point_3* xs, std::size_t n, double* w, Vector_3* gradients) const {
  for (std::size_t i = 0; i < n; ++i) w[i] = (*this)(xs[i], gradients ? gradients + i : nullptr);
}

double Winding_number::operator()(const Point_3& x, Vector_3* gradient) const {
  const double at[3] = {x.x(), x.y(), x.z()};
  double w = 0, g[3] = {0, 0, 0};
  std::int32_t stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[std::size_t(stack[--top])];
    const double r[3] = {node.centre[0] - at[0], node.centre[1] - at[1], node.centre[2] - at[2]};
    const double r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    if (r2 > node.radius2) {
      // The expansion of Σ a_i n_i·G(p_i − x), G(r) = r / ‖r‖³, about r = c − x:
      // D·G(r) + Σ_jk M_jk ∂G_j/∂r_k, with ∂G/∂r = I/‖r‖³ − 3 r rᵀ/‖r‖⁵.
      const double* D = node.dipole;
      const double* M = node.moment;
      const double inv2 = 1 / r2, inv3 = inv2 / std::sqrt(r2);
      const double rd = r[0] * D[0] + r[1] * D[1] + r[2] * D[2];
      const double trace = M[0] + M[4] + M[8];
      double Mr[3], Mtr[3];  // M r and Mᵀ r
      for (int j = 0; j < 3; ++j) {
        Mr[j] = M[3 * j] * r[0] + M[3 * j + 1] * r[1] + M[3 * j + 2] * r[2];
        Mtr[j] = M[j] * r[0] + M[3 + j] * r[1] + M[6 + j] * r[2];
      }
      const double rMr = r[0] * Mr[0] + r[1] * Mr[1] + r[2] * Mr[2];
      w += (rd + trace - 3 * rMr * inv2) * inv3;
      if (gradient)  // ∇ₓ = −∂/∂r
        for (int k = 0; k < 3; ++k)
          g[k] += (3 * rd * r[k] * inv2 - D[k] + 3 * (trace * r[k] + Mr[k] + Mtr[k]) * inv2 -
                   15 * rMr * r[k] * inv2 * inv2) * inv3;
      continue;
    }
    if (node.left >= 0) {
      stack[top++] = node.right;
      stack[top++] = node.left;
      continue;
    }
    for (std::uint32_t q = node.begin; q < node.end; ++q) {
      const double s[3] = {px_[q] - at[0], py_[q] - at[1], pz_[q] - at[2]};
      const double rho = s[0] * s[0] + s[1] * s[1] + s[2] * s[2] + soft2_[q];
      const double inv = 1 / (rho * std::sqrt(rho));
      const double sd = s[0] * anx_[q] + s[1] * any_[q] + s[2] * anz_[q];
      w += sd * inv;
      if (gradient) {
        const double an[3] = {anx_[q], any_[q], anz_[q]};
        for (int k = 0; k < 3; ++k) g[k] += (3 * sd * s[k] / rho - an[k]) * inv;
      }
    }
  }
  if (gradient) *gradient = Vector_3(g[0] * inv_4pi, g[1] * inv_4pi, g[2] * inv_4pi);
  return w * inv_4pi;
}

}  // namespace mlsurf::internal
