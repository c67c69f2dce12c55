#include <mlsurf/error.h>
#include <mlsurf/grid_values.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#ifdef _OPENMP
#include <omp.h>
#endif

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

void evaluate_bricks(Grid_values& values, const std::vector<std::uint64_t>& keys, const Cluster_evaluator& evaluate,
                     int threads, const std::function<bool(std::size_t, std::size_t)>& progress) {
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
  const int team = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel num_threads(team)
#endif
  {
    std::vector<Point_3> xs(Grid_values::brick_nodes);
    std::vector<double> out(Grid_values::brick_nodes);
    std::vector<int> local;
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 4)
#endif
    for (std::ptrdiff_t q = 0; q < n; ++q) {
      if (cancelled.load(std::memory_order_relaxed)) continue;
      const std::size_t s = slots[std::size_t(q)];
      const auto b = values.brick_coordinates(s);
      // Only nodes inside the grid; bricks at the far boundary are partial.
      xs.clear();
      local.clear();
      for (int lk = 0; lk < Grid_values::brick; ++lk)
        for (int lj = 0; lj < Grid_values::brick; ++lj)
          for (int li = 0; li < Grid_values::brick; ++li) {
            const int i = b[0] * Grid_values::brick + li, j = b[1] * Grid_values::brick + lj,
                      k = b[2] * Grid_values::brick + lk;
            if (i > grid.cells[0] || j > grid.cells[1] || k > grid.cells[2]) continue;
            xs.push_back(grid.node(i, j, k));
            local.push_back(Grid_values::local_index(li, lj, lk));
          }
      out.resize(xs.size());
      evaluate(xs.data(), xs.size(), out.data());
      float* v = values.brick_values(s);
      for (std::size_t m = 0; m < xs.size(); ++m) v[local[m]] = float(out[m]);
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
