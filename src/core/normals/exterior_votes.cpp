// Normal orientation seeds from a flood-filled voxelisation of the points.
#include "exterior_votes.h"

#include <algorithm>
#include <cmath>

namespace mlsurf::internal {

std::vector<signed char> exterior_votes(const std::vector<Point>& points, const std::vector<Vector>& normals,
                                        double spacing) {
  std::vector<signed char> votes(points.size(), 0);
  const double cell = 2 * spacing;
  CGAL::Bbox_3 box = CGAL::bbox_3(points.begin(), points.end());
  const int pad = 5;
  const long dilation = 1;  // 2 closes more gaps but fills thin parts (it flipped more of hound.off)
  long size[3];
  double low[3] = {box.xmin(), box.ymin(), box.zmin()};
  for (int a = 0; a < 3; ++a) {
    size[a] = long(std::ceil((box.max(a) - box.min(a)) / cell)) + 2 * pad + 1;
    low[a] -= pad * cell;
  }
  if (!(cell > 0) || double(size[0]) * double(size[1]) * double(size[2]) > 64e6) return votes;  // too fine: skip
  auto index = [&](const Point& p, long& q) {
    long c[3];
    for (int a = 0; a < 3; ++a) {
      c[a] = long(std::floor((p[a] - low[a]) / cell));
      if (c[a] < 0 || c[a] >= size[a]) return false;
    }
    q = (c[2] * size[1] + c[1]) * size[0] + c[0];
    return true;
  };
  enum : char { empty = 0, occupied = 1, exterior = 2, pocket = 3, inside = 4 };
  std::vector<char> cells(std::size_t(size[0] * size[1] * size[2]), empty);
  for (const Point& p : points) {
    long q;
    if (!index(p, q)) continue;
    for (long dz = -dilation; dz <= dilation; ++dz)  // the pad keeps these inside the grid
      for (long dy = -dilation; dy <= dilation; ++dy)
        for (long dx = -dilation; dx <= dilation; ++dx) cells[std::size_t(q + (dz * size[1] + dy) * size[0] + dx)] = occupied;
  }
  // Turns the `from` cells connected to `start` (6-neighbours) into `to`; returns how many.
  std::vector<long> stack;
  auto flood = [&](long start, char from, char to) {
    std::size_t count = 1;
    cells[std::size_t(start)] = to;
    stack.assign(1, start);
    const long step[3] = {1, size[0], size[0] * size[1]};
    while (!stack.empty()) {
      const long q = stack.back();
      stack.pop_back();
      const long at[3] = {q % size[0], (q / size[0]) % size[1], q / (size[0] * size[1])};
      for (int a = 0; a < 3; ++a)
        for (int s = -1; s <= 1; s += 2) {
          if (at[a] + s < 0 || at[a] + s >= size[a]) continue;
          const long r = q + s * step[a];
          if (cells[std::size_t(r)] == from) cells[std::size_t(r)] = to, stack.push_back(r), ++count;
        }
    }
    return count;
  };
  flood(0, empty, exterior);
  // Enclosed regions: the solid's inside, and small pockets (a mouth or an
  // ear's hollow closed by the dilation) whose air is really outside. Only
  // regions of at least a tenth of the largest count as inside.
  std::vector<std::pair<long, std::size_t>> regions;  // a cell of each, and its size
  for (long q = 0; q < long(cells.size()); ++q)
    if (cells[std::size_t(q)] == empty) regions.emplace_back(q, flood(q, empty, pocket));
  std::size_t largest = 0;
  for (const auto& r : regions) largest = std::max(largest, r.second);
  for (const auto& r : regions)
    if (r.second * 10 >= largest) flood(r.first, pocket, inside);
  // The first unoccupied cell met walking from p along ±n, half a cell per
  // step, at most 4 cells: farther, the walk crosses another part of the
  // surface (a closed mouth, the other jaw) and reports that part's inside.
  // (hound.off: no free cell within 3 cells, 6.0% flipped at 4, 6.9% at 8.)
  const int max_steps = 8;
  auto first_free = [&](const Point& p, const Vector& direction) {
    for (int step = 1; step <= max_steps; ++step) {
      long q;
      if (!index(p + (0.5 * step * cell) * direction, q)) return char(exterior);
      if (cells[std::size_t(q)] != occupied) return cells[std::size_t(q)];
    }
    return char(occupied);
  };
  for (std::size_t i = 0; i < points.size(); ++i) {
    const char f = first_free(points[i], normals[i]), b = first_free(points[i], -normals[i]);
    if (f == exterior && b == inside) votes[i] = 1;
    else if (f == inside && b == exterior) votes[i] = -1;
  }
  return votes;
}

}  // namespace mlsurf::internal
