#include <mlsurf/error.h>
#include <mlsurf/grid.h>
#include <mlsurf/internal/statistics.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace mlsurf {

void Grid_options::validate() const {
  const bool per_axis = resolution[1] > 0 || resolution[2] > 0;
  for (int k = 0; k < 3; ++k) {
    if (resolution[k] < 0) throw Error("the resolution must be positive");
    if (per_axis && resolution[k] < 1) throw Error("a per-axis resolution needs three positive counts");
    if (resolution[k] > max_cells)
      throw Error("a resolution of " + std::to_string(resolution[k]) + " exceeds the limit of " +
                  std::to_string(max_cells) + " cells per axis");
  }
  if (cell_size < 0 || !std::isfinite(cell_size)) throw Error("the cell size must be positive");
}

std::array<int, 3> Grid_options::parse_resolution(const std::string& text) {
  std::array<int, 3> r{0, 0, 0};
  std::stringstream s(text);
  std::string part;
  int n = 0;
  while (std::getline(s, part, ',')) {
    std::size_t used = 0;
    int value = 0;
    try {
      value = std::stoi(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (n >= 3 || used != part.size() || part.empty() || value < 2)
      throw Error("bad resolution '" + text + "'; give N or NX,NY,NZ with counts of at least 2");
    r[n++] = value;
  }
  if (n != 1 && n != 3) throw Error("bad resolution '" + text + "'; give N or NX,NY,NZ");
  return r;
}

Grid_options::Alignment Grid_options::parse_alignment(const std::string& text) {
  if (text == "axis") return Alignment::axis;
  if (text == "pca") return Alignment::pca;
  throw Error("unknown alignment '" + text + "'; use axis or pca");
}

const char* Grid_options::alignment_name(Alignment alignment) {
  return alignment == Alignment::pca ? "pca" : "axis";
}

Grid_3 make_grid(const std::vector<Point>& points, const Grid_options& options, double margin,
                 double mean_spacing, double reach) {
  options.validate();
  if (points.empty()) throw Error("cannot lay a grid over no points");
  Grid_3 grid;
  if (options.alignment == Grid_options::Alignment::pca) grid.axes = principal_axes(points).axes;
  // Extent of the data in the frame.
  std::array<double, 3> lo, hi;
  lo.fill(std::numeric_limits<double>::max());
  hi.fill(-std::numeric_limits<double>::max());
  for (const Point& p : points)
    for (int a = 0; a < 3; ++a) {
      const double t = (p - CGAL::ORIGIN) * grid.axes[a];
      lo[a] = std::min(lo[a], t), hi[a] = std::max(hi[a], t);
    }
  std::array<double, 3> extent;
  for (int a = 0; a < 3; ++a) extent[a] = hi[a] - lo[a] + 2 * margin;
  const double longest = *std::max_element(extent.begin(), extent.end());

  std::array<double, 3> cell;
  const bool per_axis = options.resolution[1] > 0;
  if (options.cell_size > 0) {
    cell.fill(options.cell_size);
  } else if (per_axis) {
    for (int a = 0; a < 3; ++a) cell[a] = extent[a] / options.resolution[a];
  } else {
    int n = options.resolution[0];
    if (n == 0) n = std::clamp(int(std::lround(longest / std::max(mean_spacing, 1e-300))), 64, 256);
    cell.fill(longest / n);
  }
  Point origin = CGAL::ORIGIN;
  for (int a = 0; a < 3; ++a) {
    if (!(cell[a] > 0)) throw Error("the grid's cell size came out zero; is the point set degenerate?");
    // One extra cell on each side keeps the band clear of the grid boundary.
    const double cells = std::ceil(extent[a] / cell[a] - 1e-9) + 2;
    if (cells > options.max_cells)
      throw Error("the grid would need " + std::to_string(long(cells)) + " cells along an axis (limit " +
                  std::to_string(options.max_cells) + "); use a larger cell size or a lower resolution");
    grid.cell_size[a] = cell[a];
    const double centre = (lo[a] + hi[a]) / 2;
    double start = centre - cells * cell[a] / 2;
    // The crop keeps the lattice: the same nodes, fewer of them. The
    // outermost cells lie wholly beyond `reach` from the data, so a surface
    // within reach never enters them (only a cut closure does).
    int first = 0, last = int(cells);
    if (reach < margin) {
      first = std::max(first, int(std::floor((lo[a] - reach - start) / cell[a])) - 1);
      last = std::min(last, int(std::ceil((hi[a] + reach - start) / cell[a])) + 1);
    }
    grid.cells[a] = last - first;
    origin = origin + (start + first * cell[a]) * grid.axes[a];
  }
  grid.origin = origin;
  return grid;
}

}  // namespace mlsurf
