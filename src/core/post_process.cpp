#include <mlsurf/post_process.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "threads.h"

namespace mlsurf {

namespace {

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
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const Point_3 start = mesh.vertices[std::size_t(i)];
    Point_3 x = start;
    for (int s = 0; s < steps; ++s) {
      Vector_3 g;
      const double value = f(x, &g);
      const double g2 = g.squared_length();
      if (std::abs(value) < 1e-6 * max_move || !(g2 > 0)) break;
      Point_3 candidate = x - (value / g2) * g;
      const Vector_3 moved = candidate - start;
      const double length = std::sqrt(moved.squared_length());
      if (length > max_move) candidate = start + (max_move / length) * moved;
      x = candidate;
    }
    mesh.vertices[std::size_t(i)] = x;
  }
}

void compute_vertex_normals(Triangle_mesh& mesh, const Cluster_gradient& gradient, double cluster_size,
                            int threads) {
  const std::size_t nv = mesh.vertices.size();
  std::vector<Vector_3> area_normals(nv, CGAL::NULL_VECTOR);
  for (const auto& t : mesh.triangles) {
    const Vector_3 n = CGAL::cross_product(mesh.vertices[t[1]] - mesh.vertices[t[0]],
                                           mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    for (std::uint32_t v : t) area_normals[v] = area_normals[v] + n;
  }
  // Sort the vertices by the cube they fall in; each run of equal keys is a cluster.
  std::vector<std::pair<std::array<long, 3>, std::uint32_t>> keyed(nv);
  for (std::uint32_t i = 0; i < nv; ++i) {
    const Point_3& p = mesh.vertices[i];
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
    std::vector<Point_3> xs;
    std::vector<Vector_3> gs;
#pragma omp for schedule(dynamic, 4)
    for (std::ptrdiff_t c = 0; c < clusters; ++c) {
      const std::size_t begin = starts[std::size_t(c)], end = starts[std::size_t(c) + 1];
      xs.clear();
      for (std::size_t q = begin; q < end; ++q) xs.push_back(mesh.vertices[keyed[q].second]);
      gs.resize(xs.size());
      gradient(xs.data(), xs.size(), gs.data());
      for (std::size_t q = begin; q < end; ++q) {
        const std::uint32_t v = keyed[q].second;
        Vector_3 g = gs[q - begin];
        double length = std::sqrt(g.squared_length());
        if (!(length > 0) || !std::isfinite(length)) {
          g = area_normals[v];
          length = std::sqrt(g.squared_length());
        }
        mesh.normals[v] = length > 0 ? g / length : Vector_3(0, 0, 1);
      }
    }
  }
}

}  // namespace mlsurf
