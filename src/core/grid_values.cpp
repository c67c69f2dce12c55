#include <mlsurf/error.h>
#include <mlsurf/grid_values.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>

#include "threads.h"

namespace mlsurf {

void Grid_values::allocate(std::vector<std::uint64_t> keys) {
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  keys_ = std::move(keys);
  slots_.clear();
  slots_.reserve(keys_.size());
  for (std::size_t s = 0; s < keys_.size(); ++s) slots_.emplace(keys_[s], std::uint32_t(s));
  values_.assign(keys_.size() * brick_nodes, std::numeric_limits<float>::quiet_NaN());
}

void Grid_values::allocate_all() {
  const auto n = brick_counts();
  std::vector<std::uint64_t> keys;
  keys.reserve(std::size_t(n[0]) * n[1] * n[2]);
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k) keys.push_back(brick_key(i, j, k));
  allocate(std::move(keys));
}

long Grid_values::slot(int bi, int bj, int bk) const {
  if (bi < 0 || bj < 0 || bk < 0) return -1;
  auto it = slots_.find(brick_key(bi, bj, bk));
  return it == slots_.end() ? -1 : long(it->second);
}

bool Grid_values::value(int i, int j, int k, float& v) const {
  if (i < 0 || j < 0 || k < 0 || i > grid_.cells[0] || j > grid_.cells[1] || k > grid_.cells[2]) return false;
  const long s = slot(i / brick, j / brick, k / brick);
  if (s < 0) return false;
  v = brick_values(std::size_t(s))[local_index(i % brick, j % brick, k % brick)];
  return true;
}

void Grid_values::set(int i, int j, int k, float v) {
  const long s = slot(i / brick, j / brick, k / brick);
  brick_values(std::size_t(s))[local_index(i % brick, j % brick, k % brick)] = v;
}

void Grid_values::raise_boundary(float v) {
  for (std::size_t s = 0; s < keys_.size(); ++s) {
    const auto b = brick_coordinates(s);
    float* values = brick_values(s);
    for (int lk = 0; lk < brick; ++lk)
      for (int lj = 0; lj < brick; ++lj)
        for (int li = 0; li < brick; ++li) {
          const int n[3] = {b[0] * brick + li, b[1] * brick + lj, b[2] * brick + lk};
          bool on_boundary = false;
          for (int a = 0; a < 3; ++a) on_boundary |= n[a] == 0 || n[a] == grid_.cells[a];
          float& x = values[local_index(li, lj, lk)];
          if (on_boundary && !(x >= v)) x = v;
        }
  }
}

namespace {

// A brick's nodes plus its +1 faces (shared with the next bricks), clipped
// to the grid: local coordinates 0..extent[a] on each axis.
constexpr int lattice = Grid_values::brick + 1;
enum : char { unknown = 0, exact = 1, proven = 2 };

// Per-thread buffers for fill_brick.
struct Scratch {
  double value[lattice * lattice * lattice];
  char state[lattice * lattice * lattice];
  std::vector<Point_3> xs;
  std::vector<double> out;
  std::vector<int> pending;  // lattice indices of xs
  std::vector<std::array<int, 6>> cubes, next;  // lo[3], hi[3] (Cube)
  std::size_t evaluated = 0;
};

int lattice_index(int x, int y, int z) { return (z * lattice + y) * lattice + x; }

// A brick's +1 faces are nodes of up to seven neighbour bricks, which would
// evaluate most of them again (hound.off at 200: a third of all evaluations
// fell on those faces). A finished brick publishes which of its own nodes it
// evaluated exactly; a brick reaching such a node reads the value instead.
// Bricks run in decreasing key order, so the +1 neighbours are usually done.
// The values do not depend on which brick evaluates a node (every evaluation
// is rounded to float, as it is stored), so neither does any decision.
struct Finished_bricks {
  explicit Finished_bricks(std::size_t bricks) : finished(bricks), exact(bricks) {}
  std::vector<std::atomic<bool>> finished;
  std::vector<std::array<std::uint64_t, Grid_values::brick_nodes / 64>> exact;  // bit per own node
};

// A cube of the brick's lattice: lo[3] then hi[3]. Corner k takes hi on axis
// a where bit a of k is set.
using Cube = std::array<int, 6>;
int corner_coordinate(const Cube& c, int k, int a) { return k >> a & 1 ? c[3 + a] : c[a]; }
int corner_index(const Cube& c, int k) {
  return lattice_index(corner_coordinate(c, k, 0), corner_coordinate(c, k, 1), corner_coordinate(c, k, 2));
}

// True when the corners share a sign and every node of the cube not yet
// exact is proven by one of them: |f(c)| > L·(|n − c| + h).
bool settled(const Grid_3& grid, const Cube& c, const double* corner, double lipschitz, double h, const Scratch& s) {
  for (int k = 1; k < 8; ++k)
    if ((corner[k] < 0) != (corner[0] < 0)) return false;
  for (int z = c[2]; z <= c[5]; ++z)
    for (int y = c[1]; y <= c[4]; ++y)
      for (int x = c[0]; x <= c[3]; ++x) {
        if (s.state[lattice_index(x, y, z)] == exact) continue;
        const int node[3] = {x, y, z};
        bool proven_here = false;
        for (int k = 0; k < 8 && !proven_here; ++k) {
          double d2 = 0;
          for (int a = 0; a < 3; ++a) d2 += CGAL::square((corner_coordinate(c, k, a) - node[a]) * grid.cell_size[a]);
          proven_here = std::abs(corner[k]) > lipschitz * (std::sqrt(d2) + h);
        }
        if (!proven_here) return false;
      }
  return true;
}

// The cube's unknown nodes get the trilinear interpolation of its corners.
void interpolate(const Cube& c, const double* corner, Scratch& s) {
  for (int z = c[2]; z <= c[5]; ++z)
    for (int y = c[1]; y <= c[4]; ++y)
      for (int x = c[0]; x <= c[3]; ++x) {
        const int q = lattice_index(x, y, z);
        if (s.state[q] != unknown) continue;
        const int node[3] = {x, y, z};
        double t[3];
        for (int a = 0; a < 3; ++a) t[a] = c[3 + a] > c[a] ? double(node[a] - c[a]) / (c[3 + a] - c[a]) : 0.0;
        double interpolated = 0;
        for (int k = 0; k < 8; ++k)
          interpolated += corner[k] * (k & 1 ? t[0] : 1 - t[0]) * (k & 2 ? t[1] : 1 - t[1]) * (k & 4 ? t[2] : 1 - t[2]);
        s.value[q] = interpolated, s.state[q] = proven;
      }
}

// Appends the cube's children: split at the midpoint of every axis longer than one cell.
void split(const Cube& c, std::vector<Cube>& out) {
  int cut[3][3], parts[3];
  for (int a = 0; a < 3; ++a) {
    const int lo = c[a], hi = c[3 + a];
    parts[a] = hi - lo >= 2 ? 2 : 1;
    cut[a][0] = lo, cut[a][1] = parts[a] == 2 ? (lo + hi) / 2 : hi, cut[a][2] = hi;
  }
  for (int pz = 0; pz < parts[2]; ++pz)
    for (int py = 0; py < parts[1]; ++py)
      for (int px = 0; px < parts[0]; ++px)
        out.push_back({cut[0][px], cut[1][py], cut[2][pz], cut[0][px + 1], cut[1][py + 1], cut[2][pz + 1]});
}

// Fills one brick by subdividing it as an octree: a cube's eight corners are
// evaluated exactly; the cube is settled (see settled()) when, with
// |∇f| ≤ L, f keeps the corners' sign everywhere inside and cannot reach zero
// within a cell of any node. Settled nodes are interpolated (same sign);
// other cubes split in eight until they are single cells. So full
// evaluations gather within a few cells of the zero set, with a sparser
// lattice the farther from it, and no grid edge with a sign change ever
// touches an interpolated node: marching cubes sees exact values wherever it
// places a vertex. lipschitz ≤ 0 evaluates every node.
void fill_brick(Grid_values& values, std::size_t slot, const Cluster_evaluator& evaluate, double lipschitz,
                Finished_bricks& finished, Scratch& s) {
  constexpr int B = Grid_values::brick;
  const Grid_3& grid = values.grid();
  const std::array<int, 3> b = values.brick_coordinates(slot);
  float* v = values.brick_values(slot);
  int first[3], extent[3];
  for (int a = 0; a < 3; ++a) first[a] = b[a] * B, extent[a] = std::min(B, grid.cells[a] - first[a]);
  long neighbour[8];  // slot of brick b + (bit 0, bit 1, bit 2) of the index, or -1
  for (int d = 1; d < 8; ++d) neighbour[d] = values.slot(b[0] + (d & 1), b[1] + (d >> 1 & 1), b[2] + (d >> 2 & 1));
  // The value of a +1 face node from the finished neighbour that owns it.
  auto published = [&](int x, int y, int z, double& value) {
    const int d = (x == B) | (y == B) << 1 | (z == B) << 2;
    const long owner = neighbour[d];
    if (owner < 0 || !finished.finished[std::size_t(owner)].load(std::memory_order_acquire)) return false;
    const int local = Grid_values::local_index(x % B, y % B, z % B);
    if (!(finished.exact[std::size_t(owner)][std::size_t(local / 64)] >> (local % 64) & 1)) return false;
    value = values.brick_values(std::size_t(owner))[local];
    return true;
  };
  std::fill(std::begin(s.state), std::end(s.state), char(unknown));
  auto flush = [&] {  // evaluates the pending nodes as one cluster
    s.evaluated += s.xs.size();
    s.out.resize(s.xs.size());
    evaluate(s.xs.data(), s.xs.size(), s.out.data());
    for (std::size_t m = 0; m < s.xs.size(); ++m)
      s.value[s.pending[m]] = double(float(s.out[m])), s.state[s.pending[m]] = exact;
    s.xs.clear();
    s.pending.clear();
  };
  auto request = [&](int x, int y, int z) {
    const int q = lattice_index(x, y, z);
    if (s.state[q] == exact) return;
    s.state[q] = exact;  // claimed; the value arrives with flush()
    if ((x == B || y == B || z == B) && published(x, y, z, s.value[q])) return;
    s.xs.push_back(grid.node(first[0] + x, first[1] + y, first[2] + z));
    s.pending.push_back(q);
  };
  if (lipschitz <= 0) {
    for (int z = 0; z <= std::min(extent[2], B - 1); ++z)
      for (int y = 0; y <= std::min(extent[1], B - 1); ++y)
        for (int x = 0; x <= std::min(extent[0], B - 1); ++x) request(x, y, z);
    flush();
  } else {
    const double h = std::max({grid.cell_size[0], grid.cell_size[1], grid.cell_size[2]});
    s.cubes.assign(1, {0, 0, 0, extent[0], extent[1], extent[2]});
    while (!s.cubes.empty()) {
      for (const Cube& c : s.cubes)
        for (int k = 0; k < 8; ++k)
          request(corner_coordinate(c, k, 0), corner_coordinate(c, k, 1), corner_coordinate(c, k, 2));
      flush();
      s.next.clear();
      for (const Cube& c : s.cubes) {
        if (c[3] - c[0] <= 1 && c[4] - c[1] <= 1 && c[5] - c[2] <= 1) continue;  // a single cell: all exact
        double corner[8];
        for (int k = 0; k < 8; ++k) corner[k] = s.value[corner_index(c, k)];
        if (settled(grid, c, corner, lipschitz, h, s)) interpolate(c, corner, s);
        else split(c, s.next);
      }
      std::swap(s.cubes, s.next);
    }
  }
  auto& exact_nodes = finished.exact[slot];
  exact_nodes.fill(0);
  for (int z = 0; z <= std::min(extent[2], B - 1); ++z)
    for (int y = 0; y <= std::min(extent[1], B - 1); ++y)
      for (int x = 0; x <= std::min(extent[0], B - 1); ++x) {
        const int q = lattice_index(x, y, z), local = Grid_values::local_index(x, y, z);
        if (s.state[q] != unknown) v[local] = float(s.value[q]);
        if (s.state[q] == exact) exact_nodes[std::size_t(local / 64)] |= std::uint64_t(1) << (local % 64);
      }
  finished.finished[slot].store(true, std::memory_order_release);
}

}  // namespace

std::size_t evaluate_bricks(Grid_values& values, const std::vector<std::uint64_t>& keys, const Cluster_evaluator& evaluate,
                     double lipschitz, int threads, const std::function<bool(std::size_t, std::size_t)>& progress) {
  std::vector<std::size_t> slots;
  if (keys.empty()) {
    for (std::size_t s = 0; s < values.brick_count(); ++s) slots.push_back(s);
  } else {
    for (std::uint64_t key : keys) {
      const auto b = Grid_values::decode(key);
      const long s = values.slot(b[0], b[1], b[2]);
      if (s >= 0) slots.push_back(std::size_t(s));
    }
  }
  std::reverse(slots.begin(), slots.end());  // +1 neighbours first: see Finished_bricks
  const std::ptrdiff_t n = std::ptrdiff_t(slots.size());
  Finished_bricks finished(values.brick_count());
  std::atomic<std::size_t> done{0};
  std::atomic<bool> cancelled{false};
  std::atomic<std::size_t> evaluated{0};
#pragma omp parallel num_threads(team_size(threads))
  {
    Scratch scratch;
#pragma omp for schedule(dynamic, 4)
    for (std::ptrdiff_t q = 0; q < n; ++q) {
      if (cancelled.load(std::memory_order_relaxed)) continue;
      const std::size_t s = slots[std::size_t(q)];
      fill_brick(values, s, evaluate, lipschitz, finished, scratch);
      const std::size_t finished = ++done;
#ifdef _OPENMP
      const bool reporter = omp_get_thread_num() == 0;
#else
      const bool reporter = true;
#endif
      if (progress && reporter && !progress(finished, std::size_t(n))) cancelled = true;
    }
    evaluated += scratch.evaluated;
  }
  if (cancelled) throw Cancelled();
  return evaluated;
}

}  // namespace mlsurf
