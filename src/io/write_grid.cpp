#include <mlsurf/error.h>
#include <mlsurf/internal/grid_io.h>
#include <mlsurf/io.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

namespace mlsurf {

namespace {

void put_big_endian(std::string& out, float value) {
  unsigned char b[4];
  std::memcpy(b, &value, 4);
  std::reverse(b, b + 4);  // legacy VTK binary is big-endian
  out.append(reinterpret_cast<const char*>(b), 4);
}

}  // namespace

void write_grid_points(const std::string& path, const Grid_values& values, double scale) {
  const Grid_3& grid = values.grid();
  std::vector<Point> points;
  std::vector<Rgb> colors;
  for (std::size_t s = 0; s < values.brick_count(); ++s) {
    const auto b = values.brick_coordinates(s);
    const float* v = values.brick_values(s);
    for (int lk = 0; lk < Grid_values::brick; ++lk)
      for (int lj = 0; lj < Grid_values::brick; ++lj)
        for (int li = 0; li < Grid_values::brick; ++li) {
          const float f = v[Grid_values::local_index(li, lj, lk)];
          if (std::isnan(f)) continue;
          points.push_back(grid.node(b[0] * Grid_values::brick + li, b[1] * Grid_values::brick + lj,
                                     b[2] * Grid_values::brick + lk));
          const double near = std::exp(-std::abs(f) / scale);
          const auto level = std::uint8_t(80 + 175 * near);
          colors.push_back(f >= 0 ? Rgb{level, 0, 0} : Rgb{0, 0, level});
        }
  }
  write_points(path, points, {}, colors);
}

void write_grid_volume(const std::string& path, const Grid_values& values,
                       const std::function<double(const Point&)>& background, std::size_t max_nodes) {
  const Grid_3& grid = values.grid();
  if (grid.node_count() > max_nodes)
    throw Error(path + ": a dense volume of " + std::to_string(grid.node_count()) + " nodes is over the limit of " +
                std::to_string(max_nodes) + "; use a lower --resolution to write it");
  const int nx = grid.cells[0] + 1, ny = grid.cells[1] + 1, nz = grid.cells[2] + 1;
  std::ostringstream header;
  header.precision(17);
  header << "# vtk DataFile Version 3.0\nmlsurf implicit function samples\nBINARY\n";
  std::string body;
  if (grid.axis_aligned()) {
    header << "DATASET STRUCTURED_POINTS\nDIMENSIONS " << nx << ' ' << ny << ' ' << nz << "\nORIGIN "
           << grid.origin.x() << ' ' << grid.origin.y() << ' ' << grid.origin.z() << "\nSPACING "
           << grid.cell_size[0] << ' ' << grid.cell_size[1] << ' ' << grid.cell_size[2] << '\n';
  } else {
    header << "DATASET STRUCTURED_GRID\nDIMENSIONS " << nx << ' ' << ny << ' ' << nz << "\nPOINTS "
           << grid.node_count() << " float\n";
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const Point p = grid.node(i, j, k);
          for (int c = 0; c < 3; ++c) put_big_endian(body, float(p[c]));
        }
    body += '\n';
  }
  std::string data;
  data.reserve(grid.node_count() * 4);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        float f;
        if (!values.value(i, j, k, f) || std::isnan(f)) f = float(background(grid.node(i, j, k)));
        put_big_endian(data, f);
      }
  std::ostringstream scalars;
  scalars << "POINT_DATA " << grid.node_count() << "\nSCALARS f float 1\nLOOKUP_TABLE default\n";
  write_file_atomically(path, header.str() + body + scalars.str() + data + "\n");
}

}  // namespace mlsurf
