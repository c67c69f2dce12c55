#include <mlsurf/error.h>
#include <mlsurf/grid_values.h>

#include <algorithm>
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

// Per-thread buffers for fill_brick.
struct Scratch {
  std::vector<Point_3> xs;
  std::vector<double> out;
  std::vector<int> local;
  std::vector<double> coarse;
  std::vector<char> known;
};

// Fills one brick. With lipschitz > 0 it first evaluates every second node
// (a coarse lattice, the brick's +1 face included), then each remaining node
// exactly only where its coarse cell cannot prove the node's sign: all eight
// coarse corners share a sign and |f| > lipschitz × (the coarse cell's
// diagonal) at each, so f cannot reach zero inside if |∇f| ≤ lipschitz.
// Proven nodes get the trilinear interpolation of the corners, which has the
// same sign; no grid edge with a sign change ever touches one, so marching
// cubes sees exact values wherever it places a vertex.
void fill_brick(const Grid_3& grid, const std::array<int, 3>& b, const Cluster_evaluator& evaluate,
                double lipschitz, float* v, Scratch& s) {
  constexpr int B = Grid_values::brick;
  int first[3], last[3];
  for (int a = 0; a < 3; ++a) first[a] = b[a] * B, last[a] = std::min(first[a] + B - 1, grid.cells[a]);
  s.xs.clear();
  s.local.clear();
  if (lipschitz <= 0) {
    for (int k = first[2]; k <= last[2]; ++k)
      for (int j = first[1]; j <= last[1]; ++j)
        for (int i = first[0]; i <= last[0]; ++i) {
          s.xs.push_back(grid.node(i, j, k));
          s.local.push_back(Grid_values::local_index(i - first[0], j - first[1], k - first[2]));
        }
    s.out.resize(s.xs.size());
    evaluate(s.xs.data(), s.xs.size(), s.out.data());
    for (std::size_t m = 0; m < s.xs.size(); ++m) v[s.local[m]] = float(s.out[m]);
    return;
  }
  // Coarse lattice: first + 2m, clamped to the grid (5 per axis at most).
  int coarse[3][5], n_coarse[3];
  for (int a = 0; a < 3; ++a) {
    n_coarse[a] = 0;
    for (int m = 0; m <= B / 2; ++m) {
      const int c = std::min(first[a] + 2 * m, grid.cells[a]);
      if (n_coarse[a] == 0 || coarse[a][n_coarse[a] - 1] != c) coarse[a][n_coarse[a]++] = c;
    }
  }
  for (int z = 0; z < n_coarse[2]; ++z)
    for (int y = 0; y < n_coarse[1]; ++y)
      for (int x = 0; x < n_coarse[0]; ++x) s.xs.push_back(grid.node(coarse[0][x], coarse[1][y], coarse[2][z]));
  s.coarse.resize(s.xs.size());
  evaluate(s.xs.data(), s.xs.size(), s.coarse.data());
  auto coarse_value = [&](int x, int y, int z) { return s.coarse[std::size_t((z * n_coarse[1] + y) * n_coarse[0] + x)]; };

  s.xs.clear();
  for (int k = first[2]; k <= last[2]; ++k)
    for (int j = first[1]; j <= last[1]; ++j)
      for (int i = first[0]; i <= last[0]; ++i) {
        const int node[3] = {i, j, k};
        int lo[3], hi[3];  // indices into coarse[a] bracketing the node
        double t[3], extent2 = 0;
        for (int a = 0; a < 3; ++a) {
          int q = 0;
          while (q + 1 < n_coarse[a] && coarse[a][q + 1] <= node[a]) ++q;
          lo[a] = q;
          hi[a] = coarse[a][q] == node[a] || q + 1 >= n_coarse[a] ? q : q + 1;
          const int span = coarse[a][hi[a]] - coarse[a][lo[a]];
          t[a] = span ? double(node[a] - coarse[a][lo[a]]) / span : 0.0;
          extent2 += CGAL::square(span * grid.cell_size[a]);
        }
        const int local = Grid_values::local_index(i - first[0], j - first[1], k - first[2]);
        if (lo[0] == hi[0] && lo[1] == hi[1] && lo[2] == hi[2]) {  // a coarse node itself
          v[local] = float(coarse_value(lo[0], lo[1], lo[2]));
          continue;
        }
        const double bound = lipschitz * std::sqrt(extent2);
        double corner[8], interpolated = 0;
        bool proven = true;
        for (int c = 0; c < 8 && proven; ++c) {
          const int cx = c & 1 ? hi[0] : lo[0], cy = c & 2 ? hi[1] : lo[1], cz = c & 4 ? hi[2] : lo[2];
          corner[c] = coarse_value(cx, cy, cz);
          proven = std::abs(corner[c]) > bound && (corner[c] < 0) == (corner[0] < 0);
          interpolated += corner[c] * (c & 1 ? t[0] : 1 - t[0]) * (c & 2 ? t[1] : 1 - t[1]) * (c & 4 ? t[2] : 1 - t[2]);
        }
        if (proven) {
          v[local] = float(interpolated);
        } else {
          s.xs.push_back(grid.node(i, j, k));
          s.local.push_back(local);
        }
      }
  s.out.resize(s.xs.size());
  evaluate(s.xs.data(), s.xs.size(), s.out.data());
  for (std::size_t m = 0; m < s.xs.size(); ++m) v[s.local[m]] = float(s.out[m]);
}

}  // namespace

void evaluate_bricks(Grid_values& values, const std::vector<std::uint64_t>& keys, const Cluster_evaluator& evaluate,
                     double lipschitz, int threads, const std::function<bool(std::size_t, std::size_t)>& progress) {
  const Grid_3& grid = values.grid();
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
  const std::ptrdiff_t n = std::ptrdiff_t(slots.size());
  std::atomic<std::size_t> done{0};
  std::atomic<bool> cancelled{false};
#ifdef _OPENMP
  const int team = team_size(threads);
#pragma omp parallel num_threads(team)
#endif
  {
    Scratch scratch;
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 4)
#endif
    for (std::ptrdiff_t q = 0; q < n; ++q) {
      if (cancelled.load(std::memory_order_relaxed)) continue;
      const std::size_t s = slots[std::size_t(q)];
      fill_brick(grid, values.brick_coordinates(s), evaluate, lipschitz, values.brick_values(s), scratch);
      const std::size_t finished = ++done;
#ifdef _OPENMP
      const bool reporter = omp_get_thread_num() == 0;
#else
      const bool reporter = true;
#endif
      if (progress && reporter && !progress(finished, std::size_t(n))) cancelled = true;
    }
  }
  (void)threads;
  if (cancelled) throw Cancelled();
}

}  // namespace mlsurf
