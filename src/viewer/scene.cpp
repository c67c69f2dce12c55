#include "scene.h"

#include <algorithm>
#include <cmath>

namespace mlsurf::viewer {

const char* view_name(View view) {
  switch (view) {
    case View::points: return "points";
    case View::constraints: return "constraints";
    case View::grid: return "grid";
    case View::mesh: return "mesh";
  }
  return "?";
}

void Colored_vertices::add(const Point& p, const std::array<float, 3>& c) {
  positions.insert(positions.end(), {float(p.x()), float(p.y()), float(p.z())});
  colors.insert(colors.end(), c.begin(), c.end());
}

std::array<float, 3> value_color(double f, double scale) {
  const std::array<float, 3>& side = f > 0 ? palette::outside : palette::inside;
  const float t = float(std::clamp(std::abs(f) / scale, 0.0, 1.0));
  // Square root: small |f| near the surface already reads as a clear colour.
  const float s = std::sqrt(t);
  return {1.0f + s * (side[0] - 1.0f), 1.0f + s * (side[1] - 1.0f), 1.0f + s * (side[2] - 1.0f)};
}

Colored_vertices input_points(const Point_cloud& cloud) {
  Colored_vertices out;
  for (const Point& p : cloud.points) out.add(p, palette::point);
  return out;
}

Colored_vertices normal_lines(const Point_cloud& cloud, double length) {
  Colored_vertices out;
  if (!cloud.has_normals()) return out;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    out.add(cloud.points[i], palette::normal);
    out.add(cloud.points[i] + length * cloud.normals[i], palette::normal);
  }
  return out;
}

Colored_vertices constraint_points(const Constraint_set& constraints) {
  Colored_vertices out;
  for (std::size_t j = 0; j < constraints.size(); ++j) {
    const Constraint_set::Kind kind = constraints.kinds[j];
    out.add(constraints.positions[j], kind == Constraint_set::Kind::surface   ? palette::surface
                                      : kind == Constraint_set::Kind::outside ? palette::outside
                                                                              : palette::inside);
  }
  return out;
}

Colored_vertices grid_nodes(const Grid_values& values, const Slice& slice, double scale, std::size_t max_nodes) {
  const Grid_3& grid = values.grid();
  const int layer = int(std::lround(std::clamp(slice.position, 0.0, 1.0) * grid.cells[slice.axis]));
  // Without a slice, every k-th node along each axis keeps the count bounded.
  int stride = 1;
  if (!slice.enabled)
    while (values.node_count() / (std::size_t(stride) * stride * stride) > max_nodes) ++stride;
  Colored_vertices out;
  constexpr int b = Grid_values::brick;
  for (std::size_t s = 0; s < values.brick_count(); ++s) {
    const auto brick = values.brick_coordinates(s);
    if (slice.enabled && (layer < brick[slice.axis] * b || layer >= brick[slice.axis] * b + b)) continue;
    const float* v = values.brick_values(s);
    for (int lk = 0; lk < b; ++lk)
      for (int lj = 0; lj < b; ++lj)
        for (int li = 0; li < b; ++li) {
          const std::array<int, 3> n{brick[0] * b + li, brick[1] * b + lj, brick[2] * b + lk};
          if (n[0] > grid.cells[0] || n[1] > grid.cells[1] || n[2] > grid.cells[2]) continue;
          if (slice.enabled ? n[slice.axis] != layer : (n[0] % stride || n[1] % stride || n[2] % stride)) continue;
          const float f = v[Grid_values::local_index(li, lj, lk)];
          if (!std::isfinite(f)) continue;
          out.add(grid.node(n[0], n[1], n[2]), value_color(f, scale));
        }
  }
  return out;
}

Mesh_buffers mesh_buffers(const Triangle_mesh& mesh) {
  Mesh_buffers out;
  out.positions.reserve(3 * mesh.vertices.size());
  for (const Point& p : mesh.vertices) out.positions.insert(out.positions.end(), {float(p.x()), float(p.y()), float(p.z())});
  out.normals.assign(3 * mesh.vertices.size(), 0.0f);
  if (mesh.normals.size() == mesh.vertices.size()) {
    for (std::size_t i = 0; i < mesh.normals.size(); ++i)
      for (int a = 0; a < 3; ++a) out.normals[3 * i + a] = float(mesh.normals[i][a]);
  } else {  // area-weighted face normals (Poisson's meshes come without)
    for (const auto& t : mesh.triangles) {
      const Vector n = CGAL::cross_product(mesh.vertices[t[1]] - mesh.vertices[t[0]],
                                             mesh.vertices[t[2]] - mesh.vertices[t[0]]);
      for (std::uint32_t v : t)
        for (int a = 0; a < 3; ++a) out.normals[3 * v + a] += float(n[a]);
    }
  }
  out.indices.reserve(3 * mesh.triangles.size());
  for (const auto& t : mesh.triangles) out.indices.insert(out.indices.end(), t.begin(), t.end());
  return out;
}

namespace {
// One spacing: long enough to read the direction, short enough not to clutter.
double normal_length(const Pipeline_result& result) {
  if (result.report.mean_spacing > 0) return result.report.mean_spacing;
  return 0.01 * bounding_box(result.cloud->points).diagonal();
}
}  // namespace

Pane_content build_pane_content(const Pipeline_result& result, const View_settings& settings) {
  Pane_content content;
  switch (settings.view) {
    case View::points:
      if (!result.cloud) break;
      content.points = input_points(*result.cloud);
      if (settings.show_normals) content.lines = normal_lines(*result.cloud, normal_length(result));
      break;
    case View::constraints:
      if (result.function && result.function->constraints()) {
        content.points = constraint_points(*result.function->constraints());
      } else if (result.function && result.cloud) {
        // Normal-constraint methods fit at the points themselves, along their normals.
        for (const Point& p : result.cloud->points) content.points.add(p, palette::surface);
        content.lines = normal_lines(*result.cloud, normal_length(result));
        content.note = std::string(result.method) + " MLS has no offset constraints: its sites are the points and their normals";
      } else {
        content.note = result.method == "poisson" ? "Poisson has no MLS constraints" : "no constraints yet";
      }
      break;
    case View::grid:
      if (result.values)
        // A quarter of the support saturates: f is about a signed distance,
        // and most of what matters lies within a few spacings of the surface.
        content.points = grid_nodes(*result.values, settings.slice, std::max(0.25 * result.report.support, 1e-300));
      else
        content.note = result.method == "poisson" ? "Poisson's grid is CGAL's own; nothing to show" : "no grid yet";
      break;
    case View::mesh:
      if (result.mesh) content.mesh = mesh_buffers(*result.mesh);
      break;
  }
  if (!result.error.empty() && content.note.empty()) content.note = result.error;
  return content;
}

std::array<double, 3> Box::center() const {
  return {0.5 * (min[0] + max[0]), 0.5 * (min[1] + max[1]), 0.5 * (min[2] + max[2])};
}

double Box::diagonal() const {
  return std::sqrt(CGAL::square(max[0] - min[0]) + CGAL::square(max[1] - min[1]) + CGAL::square(max[2] - min[2]));
}

Box bounding_box(const std::vector<Point>& points) {
  Box box;
  if (points.empty()) return box;
  for (int a = 0; a < 3; ++a) box.min[a] = box.max[a] = points[0][a];
  for (const Point& p : points)
    for (int a = 0; a < 3; ++a) box.min[a] = std::min(box.min[a], p[a]), box.max[a] = std::max(box.max[a], p[a]);
  return box;
}

}  // namespace mlsurf::viewer
