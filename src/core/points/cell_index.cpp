#include <mlsurf/internal/cell_index.h>

#include <algorithm>
#include <cmath>

namespace mlsurf::internal {

Cell_index::Cell_index(const std::vector<Point>& points, double cell, bool scan) : scan_(scan) {
  const std::vector<std::int32_t> x_of = sort_into_cells(points, cell);
  const std::size_t n = points.size();
  const std::ptrdiff_t count = std::ptrdiff_t(n);
  points_.resize(n);
  cell_x_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t q = 0; q < count; ++q) {
    const std::uint32_t i = order_[std::size_t(q)];
    points_[std::size_t(q)] = points[i], cell_x_[std::size_t(q)] = x_of[i];
  }
}

Cell_index::Cell_index(std::vector<Point>&& points, double cell, bool scan) : scan_(scan) {
  const std::vector<std::int32_t> x_of = sort_into_cells(points, cell);
  place(std::move(points), x_of);
}

Cell_index::Cell_index(std::vector<Point>&& points, const Cell_lattice& lattice) {
  const std::vector<std::int32_t> x_of = sort_into_cells(points, lattice);
  place(std::move(points), x_of);
}

void Cell_index::place(std::vector<Point>&& points, const std::vector<std::int32_t>& x_of) {
  const std::size_t n = points.size();
  const std::ptrdiff_t count = std::ptrdiff_t(n);
  cell_x_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t q = 0; q < count; ++q) cell_x_[std::size_t(q)] = x_of[order_[std::size_t(q)]];
  // points[q] becomes points[order_[q]], one cycle of the permutation at a
  // time: each place is read before it is written, but the cycle's first,
  // which is kept aside.
  std::vector<bool> placed(n, false);
  for (std::size_t start = 0; start < n; ++start) {
    if (placed[start]) continue;
    const Point first = points[start];
    std::size_t at = start;
    for (;;) {
      placed[at] = true;
      const std::size_t from = order_[at];
      if (from == start) {
        points[at] = first;
        break;
      }
      points[at] = points[from];
      at = from;
    }
  }
  points_ = std::move(points);
}

Cell_lattice Cell_lattice::fit(const double lo[3], const double hi[3], std::size_t n, double cell) {
  // The row table holds at most max(2^20, 4 per point) rows, so it stays
  // small beside the points on any data (a flat or thin cloud with a tiny
  // support would otherwise ask for billions); coarser cells only make each
  // query test more points.
  const double row_cap = std::min(std::max(double(1 << 20), 4.0 * double(n)), double(1u << 31));
  if (!(cell > 0) || !std::isfinite(cell))  // one cell
    cell = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1.0}) * 2;
  auto count_cells = [&](int a) {
    const double c = std::floor((hi[a] - lo[a]) / cell) + 1;
    return std::isfinite(c) ? std::min(c, 1e9) : 1.0;
  };
  while (count_cells(1) * count_cells(2) > row_cap) cell *= 2;
  Cell_lattice lattice;
  for (int a = 0; a < 3; ++a) lattice.origin[a] = lo[a], lattice.cells[a] = int(count_cells(a));
  lattice.inverse_cell = 1 / cell;
  return lattice;
}

int Cell_lattice::cell_of(double x, int axis) const {
  const double c = std::floor((x - origin[axis]) * inverse_cell);
  return int(std::clamp(c, 0.0, double(cells[axis] - 1)));
}

std::vector<std::int32_t> Cell_index::sort_into_cells(const std::vector<Point>& points, double cell) {
  if (points.empty()) {
    row_start_.assign(2, 0);
    return {};
  }
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a) lo[a] = hi[a] = points[0][a];
  for (const Point& p : points)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
  return sort_into_cells(points, Cell_lattice::fit(lo, hi, points.size(), cell));
}

std::vector<std::int32_t> Cell_index::sort_into_cells(const std::vector<Point>& points, const Cell_lattice& lattice) {
  lattice_ = lattice;
  const std::size_t n = points.size();
  if (n == 0) {
    row_start_.assign(2, 0);
    return {};
  }
  // The window of the lattice the points occupy.
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) lo[a] = hi[a] = lattice_.cell_of(points[0][a], a);
  for (const Point& p : points)
    for (int a = 0; a < 3; ++a) {
      const int c = lattice_.cell_of(p[a], a);
      lo[a] = std::min(lo[a], c), hi[a] = std::max(hi[a], c);
    }
  for (int a = 0; a < 3; ++a) first_[a] = lo[a], cells_[a] = hi[a] - lo[a] + 1;

  // Counting sort by row, then each row by x cell (ties by position, so the
  // order is deterministic). The cells and the rows' sorts run in parallel,
  // the counts and the scatter serially: the same order at any team size.
  const std::size_t rows = std::size_t(cells_[1]) * std::size_t(cells_[2]);
  const std::ptrdiff_t count = std::ptrdiff_t(n);
  std::vector<std::uint32_t> row_of(n);
  std::vector<std::int32_t> x_of(n);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t s = 0; s < count; ++s) {
    const Point& p = points[std::size_t(s)];
    row_of[std::size_t(s)] =
        std::uint32_t(std::size_t(cell_of(p.z(), 2)) * std::size_t(cells_[1]) + std::size_t(cell_of(p.y(), 1)));
    x_of[std::size_t(s)] = cell_of(p.x(), 0);
  }
  row_start_.assign(rows + 1, 0);
  for (std::uint32_t r : row_of) ++row_start_[r + 1];
  for (std::size_t r = 0; r < rows; ++r) row_start_[r + 1] += row_start_[r];
  order_.resize(n);
  std::vector<std::uint32_t> fill(row_start_.begin(), row_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) order_[fill[row_of[i]]++] = std::uint32_t(i);
  const std::ptrdiff_t row_count = std::ptrdiff_t(rows);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t r = 0; r < row_count; ++r)
    std::sort(order_.begin() + row_start_[std::size_t(r)], order_.begin() + row_start_[std::size_t(r) + 1],
              [&](std::uint32_t a, std::uint32_t b) { return x_of[a] != x_of[b] ? x_of[a] < x_of[b] : a < b; });
  return x_of;
}

// The cell of the index's window, clamped to the window (a query beyond the
// points scans the cells at the window's edge, and tests their points).
int Cell_index::cell_of(double x, int axis) const {
  const double c = std::floor((x - lattice_.origin[axis]) * lattice_.inverse_cell) - first_[axis];
  return int(std::clamp(c, 0.0, double(cells_[axis] - 1)));
}

template <class Visit>
void Cell_index::for_each_in_box(const Point& q, double r, const Visit& visit) const {
  if (points_.empty()) return;
  if (scan_) {
    for (std::size_t i = 0; i < points_.size(); ++i)
      if (!visit(i)) return;
    return;
  }
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) lo[a] = cell_of(q[a] - r, a), hi[a] = cell_of(q[a] + r, a);
  for (int z = lo[2]; z <= hi[2]; ++z)
    for (int y = lo[1]; y <= hi[1]; ++y) {
      const std::size_t row = std::size_t(z) * std::size_t(cells_[1]) + std::size_t(y);
      const auto begin = cell_x_.begin() + row_start_[row], end = cell_x_.begin() + row_start_[row + 1];
      for (auto it = std::lower_bound(begin, end, lo[0]); it != end && *it <= hi[0]; ++it)
        if (!visit(std::size_t(it - cell_x_.begin()))) return;
    }
}

void Cell_index::within_radius(const Point& q, double r, std::vector<std::size_t>& out) const {
  out.clear();
  const double r2 = r * r;
  for_each_in_box(q, r, [&](std::size_t i) {
    if (CGAL::squared_distance(points_[i], q) < r2) out.push_back(i);
    return true;
  });
}

bool Cell_index::any_within(const Point& q, double r) const {
  const double r2 = r * r;
  bool found = false;
  for_each_in_box(q, r, [&](std::size_t i) {
    found = CGAL::squared_distance(points_[i], q) < r2;
    return !found;
  });
  return found;
}

bool Cell_index::any_nearer(const Point& q, double squared) const {
  bool found = false;
  for_each_in_box(q, std::sqrt(squared) * (1 + 1e-9), [&](std::size_t i) {  // the box holds every nearer point
    found = CGAL::squared_distance(points_[i], q) < squared;
    return !found;
  });
  return found;
}

}  // namespace mlsurf::internal
