// The generalised winding number of an oriented point cloud (winding_number.h).
#include <mlsurf/internal/winding_number.h>

#include "target_clones.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

namespace mlsurf::internal {

namespace {
constexpr std::uint32_t leaf_size = 16;
// A node is far beyond β × its radius: on hound.off |error| 0.016 median and
// 0.07 at the 99th percentile against the plain sum, 1 µs a query.
constexpr double beta = 1.5;
constexpr double pi = 3.14159265358979323846;
constexpr double inv_4pi = 0.25 / pi;
constexpr std::size_t max_depth = 64;  // median splits: depth ≈ log2(n / leaf_size)
}  // namespace

Winding_number::Winding_number(const std::vector<Point>& points, const std::vector<Vector>& normals,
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
    const Point& p = in.points[i];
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

namespace {

// Four queries side by side. Each lane does the same arithmetic in the same
// order as a query alone, whichever lane it is and whatever its neighbours
// do (they only choose which of its terms are added), so w(x) has the same
// bits in any batch, and operator() is a batch of one.
constexpr int lanes = 4;
using Lanes = double __attribute__((vector_size(lanes * sizeof(double))));
using Mask = std::int64_t __attribute__((vector_size(lanes * sizeof(std::int64_t))));
// What the batch stores of them, aligned to their whole size, each vector
// first: baseline code aligns a vector of four to 16 bytes, and visit()'s
// AVX2 clone loads and stores it as 32-byte aligned.
struct alignas(32) Lane_block {
  Lanes v;
};
struct alignas(32) Near_group {
  Mask mask;             // its lanes still near
  std::uint32_t group;  // which four queries
};

bool any(const Mask& m) {
  for (int l = 0; l < lanes; ++l)
    if (m[l]) return true;
  return false;
}

Lanes sqrt_lanes(const Lanes& v) {
  Lanes r{};
  for (int l = 0; l < lanes; ++l) r[l] = std::sqrt(v[l]);
  return r;
}

}  // namespace

struct Winding_number::Batch {
  std::vector<Lane_block> x[3], w, g[3];
  std::vector<std::vector<Near_group>> active;  // per depth: groups of lanes still near
};

void Winding_number::evaluate(const Point* xs, std::size_t n, double* out, Vector* gradients) const {
  if (n == 0) return;
  thread_local Batch b;
  const std::size_t groups = (n + lanes - 1) / lanes;
  for (int a = 0; a < 3; ++a) b.x[a].resize(groups), b.g[a].assign(groups, Lane_block{});
  b.w.assign(groups, Lane_block{});
  for (std::size_t i = 0; i < groups * lanes; ++i) {
    const Point& p = xs[std::min(i, n - 1)];  // the last lanes repeat the last query
    for (int a = 0; a < 3; ++a) b.x[a][i / lanes].v[i % lanes] = p[a];
  }
  b.active.resize(max_depth + 2);  // never again inside visit(): it holds references into it
  b.active[0].clear();
  for (std::uint32_t q = 0; q < groups; ++q) b.active[0].push_back(Near_group{Mask{-1, -1, -1, -1}, q});
  visit(0, 0, b, gradients != nullptr);
  for (std::size_t i = 0; i < n; ++i) {
    out[i] = b.w[i / lanes].v[i % lanes] * inv_4pi;
    if (gradients)
      *gradients++ = Vector(b.g[0][i / lanes].v[i % lanes] * inv_4pi, b.g[1][i / lanes].v[i % lanes] * inv_4pi,
                              b.g[2][i / lanes].v[i % lanes] * inv_4pi);
  }
}

// The groups active at `depth` meet node `id`: lanes far from it add its
// expansion, the others go on to its children (or its points) in the order
// a single query's depth-first traversal takes. Four doubles a lane group:
// with AVX2 one instruction each, so it is cloned for it (the hole cap's
// queries took 3.5 times as long in baseline code).
MLSURF_TARGET_CLONES void Winding_number::visit(std::int32_t id, std::size_t depth, Batch& b, bool gradient) const {
  const Node& node = nodes_[std::size_t(id)];
  auto& near = b.active[depth + 1];
  near.clear();
  const double* D = node.dipole;
  const double* M = node.moment;
  const double trace = M[0] + M[4] + M[8];
  for (const auto& [mask, group] : b.active[depth]) {
    const Lanes r[3] = {node.centre[0] - b.x[0][group].v, node.centre[1] - b.x[1][group].v,
                        node.centre[2] - b.x[2][group].v};
    const Lanes r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    const Mask far = (r2 > node.radius2) & mask;
    if (any(far)) {
      // The expansion of Σ a_i n_i·G(p_i − x), G(r) = r / ‖r‖³, about r = c − x:
      // D·G(r) + Σ_jk M_jk ∂G_j/∂r_k, with ∂G/∂r = I/‖r‖³ − 3 r rᵀ/‖r‖⁵.
      const Lanes inv2 = 1 / r2, inv3 = inv2 / sqrt_lanes(r2);
      const Lanes rd = r[0] * D[0] + r[1] * D[1] + r[2] * D[2];
      Lanes Mr[3], Mtr[3];  // M r and Mᵀ r
      for (int j = 0; j < 3; ++j) {
        Mr[j] = M[3 * j] * r[0] + M[3 * j + 1] * r[1] + M[3 * j + 2] * r[2];
        Mtr[j] = M[j] * r[0] + M[3 + j] * r[1] + M[6 + j] * r[2];
      }
      const Lanes rMr = r[0] * Mr[0] + r[1] * Mr[1] + r[2] * Mr[2];
      const Lanes zero{};
      b.w[group].v += far ? (rd + trace - 3 * rMr * inv2) * inv3 : zero;
      if (gradient)  // ∇ₓ = −∂/∂r
        for (int k = 0; k < 3; ++k)
          b.g[k][group].v += far ? (3 * rd * r[k] * inv2 - D[k] + 3 * (trace * r[k] + Mr[k] + Mtr[k]) * inv2 -
                                  15 * rMr * r[k] * inv2 * inv2) * inv3
                               : zero;
    }
    const Mask rest = mask & ~far;
    if (any(rest)) near.push_back(Near_group{rest, group});
  }
  if (near.empty()) return;
  if (node.left >= 0) {
    visit(node.left, depth + 1, b, gradient);
    visit(node.right, depth + 1, b, gradient);
    return;
  }
  const Lanes zero{};
  for (const auto& [mask, group] : near)
    for (std::uint32_t q = node.begin; q < node.end; ++q) {
      const Lanes s[3] = {px_[q] - b.x[0][group].v, py_[q] - b.x[1][group].v, pz_[q] - b.x[2][group].v};
      const Lanes rho = s[0] * s[0] + s[1] * s[1] + s[2] * s[2] + soft2_[q];
      const Lanes inv = 1 / (rho * sqrt_lanes(rho));
      const Lanes sd = s[0] * anx_[q] + s[1] * any_[q] + s[2] * anz_[q];
      b.w[group].v += mask ? sd * inv : zero;
      if (gradient) {
        const double an[3] = {anx_[q], any_[q], anz_[q]};
        for (int k = 0; k < 3; ++k) b.g[k][group].v += mask ? (3 * sd * s[k] / rho - an[k]) * inv : zero;
      }
    }
}

double Winding_number::operator()(const Point& x, Vector* gradient) const {
  double w = 0;
  evaluate(&x, 1, &w, gradient);
  return w;
}

}  // namespace mlsurf::internal
