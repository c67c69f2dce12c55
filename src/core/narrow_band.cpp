#include <mlsurf/narrow_band.h>

#include <algorithm>
#include <cmath>

namespace mlsurf {

namespace {

constexpr int B = Grid_values::brick;

// Bricks whose nodes can lie within `radius` of some point (ball bounding
// box), in increasing key order. Marked in a flag per brick of the grid (the
// region labels below take an int per brick anyway): sorting the ~20 keys
// each point touches, to drop the duplicates, was most of this stage.
std::vector<std::uint64_t> bricks_near_points(const Grid_3& grid, const std::array<int, 3>& counts,
                                              const std::vector<Point_3>& points, double radius) {
  auto linear = [&](int i, int j, int k) { return (std::size_t(i) * counts[1] + j) * counts[2] + k; };
  std::vector<char> near(std::size_t(counts[0]) * counts[1] * counts[2], 0);
  const std::ptrdiff_t n = std::ptrdiff_t(points.size());
  // In parallel: threads may set the same flag, to the same value, so the
  // stores are atomic (relaxed) and the flags the same at any team size.
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t q = 0; q < n; ++q) {
    const Point_3& p = points[std::size_t(q)];
    const auto g = grid.to_grid(p);
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      const double r = radius / grid.cell_size[a];
      lo[a] = std::clamp(int(std::floor((g[a] - r) / B)), 0, counts[a] - 1);
      hi[a] = std::clamp(int(std::floor((g[a] + r) / B)), 0, counts[a] - 1);
    }
    for (int i = lo[0]; i <= hi[0]; ++i)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int k = lo[2]; k <= hi[2]; ++k) __atomic_store_n(&near[linear(i, j, k)], char(1), __ATOMIC_RELAXED);
  }
  std::vector<std::uint64_t> keys;  // i, then j, then k: increasing key
  for (int i = 0; i < counts[0]; ++i)
    for (int j = 0; j < counts[1]; ++j)
      for (int k = 0; k < counts[2]; ++k)
        if (near[linear(i, j, k)]) keys.push_back(Grid_values::brick_key(i, j, k));
  return keys;
}

}  // namespace

Narrow_band build_narrow_band(const Grid_3& grid, const std::vector<Point_3>& points, double radius,
                              const std::function<double(const Point_3&)>& far_field) {
  const std::array<int, 3> n = Grid_values(grid).brick_counts();
  Narrow_band result;
  result.band = bricks_near_points(grid, n, points, radius);

  // Label the regions of non-band bricks: −1 band, 0 unvisited, 1.. regions.
  const std::size_t total = std::size_t(n[0]) * n[1] * n[2];
  auto linear = [&](int i, int j, int k) { return (std::size_t(k) * n[1] + j) * n[0] + i; };
  std::vector<int> label(total, 0);
  for (std::uint64_t key : result.band) {
    const auto b = Grid_values::decode(key);
    label[linear(b[0], b[1], b[2])] = -1;
  }
  int regions = 0;
  std::vector<std::array<int, 3>> stack;
  auto flood = [&](int i, int j, int k) {
    if (label[linear(i, j, k)] != 0) return;
    ++regions;
    stack.push_back({i, j, k});
    label[linear(i, j, k)] = regions;
    while (!stack.empty()) {
      const auto c = stack.back();
      stack.pop_back();
      for (int a = 0; a < 3; ++a)
        for (int step : {-1, 1}) {
          auto d = c;
          d[a] += step;
          if (d[a] < 0 || d[a] >= n[a]) continue;
          int& l = label[linear(d[0], d[1], d[2])];
          if (l == 0) l = regions, stack.push_back(d);
        }
    }
  };
  // Region 1.. that touch the grid boundary are all outside; flood them first.
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
        if (i == 0 || j == 0 || k == 0 || i == n[0] - 1 || j == n[1] - 1 || k == n[2] - 1) flood(i, j, k);
  const int outer_regions = regions;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) flood(i, j, k);

  // The shell: non-band bricks next to the band (26-neighbourhood).
  std::vector<std::uint64_t> shell;
  for (std::uint64_t key : result.band) {
    const auto b = Grid_values::decode(key);
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj)
        for (int dk = -1; dk <= 1; ++dk) {
          const int i = b[0] + di, j = b[1] + dj, k = b[2] + dk;
          if (i < 0 || j < 0 || k < 0 || i >= n[0] || j >= n[1] || k >= n[2]) continue;
          if (label[linear(i, j, k)] > 0) shell.push_back(Grid_values::brick_key(i, j, k));
        }
  }
  std::sort(shell.begin(), shell.end());
  shell.erase(std::unique(shell.begin(), shell.end()), shell.end());

  // Enclosed regions vote with the far field at their shell bricks' centres
  // (the far fields in parallel, the votes counted in order).
  std::vector<signed char> vote(shell.size(), 0);
  const std::ptrdiff_t shell_count = std::ptrdiff_t(shell.size());
#pragma omp parallel for schedule(dynamic, 64)
  for (std::ptrdiff_t q = 0; q < shell_count; ++q) {
    const auto b = Grid_values::decode(shell[std::size_t(q)]);
    if (label[linear(b[0], b[1], b[2])] <= outer_regions) continue;
    const Point_3 centre = grid.node(long(b[0]) * B + B / 2, long(b[1]) * B + B / 2, long(b[2]) * B + B / 2);
    vote[std::size_t(q)] = far_field(centre) >= 0 ? 1 : -1;
  }
  std::vector<long> votes(std::size_t(regions) + 1, 0);
  for (std::size_t q = 0; q < shell.size(); ++q) {
    const auto b = Grid_values::decode(shell[q]);
    votes[std::size_t(label[linear(b[0], b[1], b[2])])] += vote[q];
  }
  result.shell = std::move(shell);
  result.shell_sign.reserve(result.shell.size());
  for (std::uint64_t key : result.shell) {
    const auto b = Grid_values::decode(key);
    const int l = label[linear(b[0], b[1], b[2])];
    result.shell_sign.push_back(l <= outer_regions || votes[std::size_t(l)] >= 0 ? 1 : -1);
  }
  return result;
}

void allocate_narrow_band(Grid_values& values, const Narrow_band& band, double shell_magnitude) {
  std::vector<std::uint64_t> keys = band.band;
  keys.insert(keys.end(), band.shell.begin(), band.shell.end());
  values.allocate(std::move(keys));
  for (std::size_t q = 0; q < band.shell.size(); ++q) {
    const auto b = Grid_values::decode(band.shell[q]);
    float* v = values.brick_values(std::size_t(values.slot(b[0], b[1], b[2])));
    std::fill(v, v + Grid_values::brick_nodes, float(band.shell_sign[q] * shell_magnitude));
  }
}

}  // namespace mlsurf
