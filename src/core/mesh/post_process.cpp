#include <mlsurf/internal/post_process.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include <mlsurf/internal/threads.h>

namespace mlsurf {

namespace {

// Sum of the (area-weighted) normals of each vertex's triangles.
std::vector<Vector> area_weighted_normals(const Triangle_mesh& mesh) {
  std::vector<Vector> normals(mesh.vertices.size(), CGAL::NULL_VECTOR);
  for (const auto& t : mesh.triangles) {
    const Vector n = CGAL::cross_product(mesh.vertices[t[1]] - mesh.vertices[t[0]],
                                           mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    for (std::uint32_t v : t) normals[v] = normals[v] + n;
  }
  return normals;
}

// g normalised, or the fallback normalised where g vanishes or is not finite.
Vector unit_or_fallback(const Vector& g, const Vector& fallback) {
  double length = std::sqrt(g.squared_length());
  if (length > 0 && std::isfinite(length)) return g / length;
  length = std::sqrt(fallback.squared_length());
  return length > 0 ? fallback / length : Vector(0, 0, 1);
}

// Central-difference gradient of the stored values at node n, in grid units
// (per cell along each axis); false when the node itself is not stored.
bool node_gradient(const Grid_values& values, const std::array<int, 3>& n, double g[3]) {
  float centre;
  if (!values.value(n[0], n[1], n[2], centre)) return false;
  for (int a = 0; a < 3; ++a) {
    std::array<int, 3> lo = n, hi = n;
    --lo[a], ++hi[a];
    float minus, plus;
    const bool has_minus = values.value(lo[0], lo[1], lo[2], minus) && std::isfinite(minus);
    const bool has_plus = values.value(hi[0], hi[1], hi[2], plus) && std::isfinite(plus);
    if (has_minus && has_plus) g[a] = 0.5 * (double(plus) - double(minus));
    else if (has_plus) g[a] = double(plus) - double(centre);
    else if (has_minus) g[a] = double(centre) - double(minus);
    else g[a] = 0;
  }
  return true;
}

// Triangle components through shared vertices, which for a manifold mesh are
// the edge-connected ones.
std::vector<std::uint32_t> triangle_components(const Triangle_mesh& mesh, std::uint32_t& count) {
  std::vector<std::uint32_t> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& t : mesh.triangles) {
    parent[find(t[0])] = find(t[1]);
    parent[find(t[1])] = find(t[2]);
  }
  std::vector<std::uint32_t> id(mesh.vertices.size(), ~0u), result(mesh.triangles.size());
  count = 0;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    std::uint32_t& c = id[find(mesh.triangles[f][0])];
    if (c == ~0u) c = count++;
    result[f] = c;
  }
  return result;
}

}  // namespace

std::size_t remove_small_components(Triangle_mesh& mesh, double min_fraction) {
  if (min_fraction <= 0 || mesh.triangles.empty()) return 0;
  std::uint32_t count = 0;
  const std::vector<std::uint32_t> component = triangle_components(mesh, count);
  std::vector<std::size_t> size(count, 0);
  for (std::uint32_t c : component) ++size[c];
  const std::size_t largest = *std::max_element(size.begin(), size.end());
  std::vector<char> keep(count);
  std::size_t removed = 0;
  for (std::uint32_t c = 0; c < count; ++c) {
    keep[c] = double(size[c]) >= min_fraction * double(largest);
    removed += !keep[c];
  }
  if (removed == 0) return 0;
  std::vector<std::uint32_t> new_index(mesh.vertices.size(), ~0u);
  Triangle_mesh kept;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    if (!keep[component[f]]) continue;
    std::array<std::uint32_t, 3> t;
    for (int k = 0; k < 3; ++k) {
      std::uint32_t& v = new_index[mesh.triangles[f][k]];
      if (v == ~0u) {
        v = std::uint32_t(kept.vertices.size());
        kept.vertices.push_back(mesh.vertices[mesh.triangles[f][k]]);
        if (!mesh.normals.empty()) kept.normals.push_back(mesh.normals[mesh.triangles[f][k]]);
      }
      t[k] = v;
    }
    kept.triangles.push_back(t);
  }
  mesh = std::move(kept);
  return removed;
}

void project_to_surface(Triangle_mesh& mesh, const Value_and_gradient& f, int steps, double max_move,
                        int threads) {
  const std::ptrdiff_t n = std::ptrdiff_t(mesh.vertices.size());
#pragma omp parallel for schedule(dynamic, 256) num_threads(team_size(threads))
  for (std::ptrdiff_t i = 0; i < n; ++i)
    mesh.vertices[std::size_t(i)] =
        project_onto_zero_set(f, mesh.vertices[std::size_t(i)], steps, 1e-6 * max_move, max_move).point;
}

void compute_vertex_normals(Triangle_mesh& mesh, const Cluster_gradient& gradient, double cluster_size,
                            int threads) {
  const std::size_t nv = mesh.vertices.size();
  const std::vector<Vector> area_normals = area_weighted_normals(mesh);
  // Sort the vertices by the cube they fall in; each run of equal keys is a cluster.
  std::vector<std::pair<std::array<long, 3>, std::uint32_t>> keyed(nv);
  for (std::uint32_t i = 0; i < nv; ++i) {
    const Point& p = mesh.vertices[i];
    keyed[i] = {{long(std::floor(p.x() / cluster_size)), long(std::floor(p.y() / cluster_size)),
                 long(std::floor(p.z() / cluster_size))},
                i};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<std::size_t> starts;
  for (std::size_t q = 0; q < nv; ++q)
    if (q == 0 || keyed[q].first != keyed[q - 1].first) starts.push_back(q);
  starts.push_back(nv);
  mesh.normals.assign(nv, CGAL::NULL_VECTOR);
  const std::ptrdiff_t clusters = std::ptrdiff_t(starts.size()) - 1;
#pragma omp parallel num_threads(team_size(threads))
  {
    std::vector<Point> xs;
    std::vector<Vector> gs;
#pragma omp for schedule(dynamic, 4)
    for (std::ptrdiff_t c = 0; c < clusters; ++c) {
      const std::size_t begin = starts[std::size_t(c)], end = starts[std::size_t(c) + 1];
      xs.clear();
      for (std::size_t q = begin; q < end; ++q) xs.push_back(mesh.vertices[keyed[q].second]);
      gs.resize(xs.size());
      gradient(xs.data(), xs.size(), gs.data());
      for (std::size_t q = begin; q < end; ++q) {
        const std::uint32_t v = keyed[q].second;
        mesh.normals[v] = unit_or_fallback(gs[q - begin], area_normals[v]);
      }
    }
  }
}

void compute_grid_normals(Triangle_mesh& mesh, const Grid_values& values, int threads) {
  const Grid_3& grid = values.grid();
  mesh.normals.assign(mesh.vertices.size(), CGAL::NULL_VECTOR);
  const std::ptrdiff_t nv = std::ptrdiff_t(mesh.vertices.size());
  // Some gradient vanished, or a vertex lies in the grid's outermost cells:
  // those vertices take their triangles' normal. The outermost cells hold
  // surface only where the box cuts a hole's closure (raise_boundary), and
  // that cut is flat while f's differences there read the inside's values.
  bool needs_triangle_normals = false;
#pragma omp parallel for schedule(dynamic, 1024) num_threads(team_size(threads)) reduction(|| : needs_triangle_normals)
  for (std::ptrdiff_t v = 0; v < nv; ++v) {
    const std::array<double, 3> x = grid.to_grid(mesh.vertices[std::size_t(v)]);
    bool cut_by_the_box = false;
    for (int a = 0; a < 3; ++a) cut_by_the_box |= x[a] < 1 || x[a] > grid.cells[a] - 1;
    if (cut_by_the_box) {
      needs_triangle_normals = true;
      continue;
    }
    int base[3];
    double t[3];
    for (int a = 0; a < 3; ++a) {
      base[a] = std::clamp(int(std::floor(x[a])), 0, std::max(grid.cells[a] - 1, 0));
      t[a] = std::clamp(x[a] - base[a], 0.0, 1.0);
    }
    double sum[3] = {0, 0, 0}, weight = 0;
    for (int c = 0; c < 8; ++c) {
      const std::array<int, 3> n{base[0] + (c & 1), base[1] + (c >> 1 & 1), base[2] + (c >> 2 & 1)};
      double g[3];
      if (!node_gradient(values, n, g)) continue;
      const double w = (c & 1 ? t[0] : 1 - t[0]) * (c & 2 ? t[1] : 1 - t[1]) * (c & 4 ? t[2] : 1 - t[2]);
      for (int a = 0; a < 3; ++a) sum[a] += w * g[a];
      weight += w;
    }
    Vector gradient = CGAL::NULL_VECTOR;  // back to world units: per cell → per length, along the frame
    if (weight > 0)
      for (int a = 0; a < 3; ++a) gradient = gradient + (sum[a] / grid.cell_size[a]) * grid.axes[a];
    const double length = std::sqrt(gradient.squared_length());
    if (length > 0 && std::isfinite(length)) mesh.normals[std::size_t(v)] = gradient / length;
    else needs_triangle_normals = true;
  }
  // The area-weighted normals only where needed: a serial pass over every
  // triangle (1M-point sample: a tenth of this stage, and its array's pages).
  if (!needs_triangle_normals) return;
  const std::vector<Vector> area_normals = area_weighted_normals(mesh);
  for (std::size_t v = 0; v < mesh.normals.size(); ++v)
    if (mesh.normals[v] == CGAL::NULL_VECTOR) mesh.normals[v] = unit_or_fallback(CGAL::NULL_VECTOR, area_normals[v]);
}

}  // namespace mlsurf
