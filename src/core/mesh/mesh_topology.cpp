#include <mlsurf/mesh_topology.h>

#include <algorithm>
#include <array>
#include <numeric>
#include <sstream>

#include <mlsurf/internal/threads.h>
#include <mlsurf/internal/union_find.h>
#include <mlsurf/internal/vertex_corners.h>

namespace mlsurf {

using internal::Union_find;

int Mesh_topology::genus() const {
  int sum = 0;
  for (int g : component_genus) {
    if (g < 0) return -1;
    sum += g;
  }
  return sum;
}

std::string Mesh_topology::summary() const {
  std::ostringstream s;
  s << (closed() ? "closed" : "open (" + std::to_string(boundary_edges) + " boundary edges)") << ", "
    << (manifold() ? "manifold" : "NON-MANIFOLD") << ", " << (oriented() ? "oriented" : "MISORIENTED") << ", "
    << components << (components == 1 ? " component" : " components") << ", genus ";
  if (genus() >= 0) s << genus();
  else s << "undefined";
  if (degenerate_triangles) s << ", " << degenerate_triangles << " degenerate triangles";
  return s.str();
}

std::string Mesh_topology::to_json() const {
  auto flag = [](bool b) { return b ? "true" : "false"; };
  std::ostringstream s;
  s << "{\"vertices\": " << vertices << ", \"triangles\": " << triangles << ", \"closed\": " << flag(closed())
    << ", \"edge_manifold\": " << flag(edge_manifold()) << ", \"manifold\": " << flag(manifold())
    << ", \"oriented\": " << flag(oriented()) << ", \"components\": " << components << ", \"genus\": " << genus()
    << "}";
  return s.str();
}

Mesh_topology analyze_topology(const Triangle_mesh& mesh, int threads) {
  Mesh_topology t;
  t.triangles = mesh.triangles.size();
  const std::size_t nv = mesh.vertices.size();
  std::vector<char> used(nv, 0);
  for (const auto& tri : mesh.triangles) {
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] ||
        CGAL::cross_product(mesh.vertices[tri[1]] - mesh.vertices[tri[0]],
                            mesh.vertices[tri[2]] - mesh.vertices[tri[0]]) == CGAL::NULL_VECTOR)
      ++t.degenerate_triangles;
    for (std::uint32_t v : tri) used[v] = 1;
  }
  t.vertices = std::size_t(std::count(used.begin(), used.end(), 1));

  // The triangles around each vertex (a triangle that repeats a vertex is
  // listed once per corner).
  const internal::Vertex_corners around_vertex(mesh);
  const std::vector<std::uint32_t>& first = around_vertex.first;
  std::vector<std::uint32_t> incident(around_vertex.corners.size());
  for (std::size_t q = 0; q < incident.size(); ++q) incident[q] = around_vertex.corners[q] / 3;

  // Edges {a, b}, a ≤ b, found from a's triangles: a sort of a handful of
  // half-edges per vertex instead of a hash map over all edges (1.6 s of a
  // 1.8M-triangle mesh's 1.7 s went to the map). Uses and orientation: a
  // consistently oriented closed edge is used once a→b and once b→a.
  // Vertices in a fixed number of runs, in parallel, each run's findings
  // merged in order: the same result with any number of threads.
  struct Half_edge { std::uint32_t other, triangle; int forward; };
  struct Edge { std::uint32_t first_triangle; int uses; };
  struct Run {
    std::vector<Edge> edges;
    std::vector<std::array<std::uint32_t, 2>> joins;  // triangles that share an edge
    std::size_t boundary = 0, non_manifold_edges = 0, misoriented = 0, non_manifold_vertices = 0;
  };
  constexpr std::size_t run_count = 64;
  std::vector<Run> runs(run_count);
#pragma omp parallel for schedule(dynamic, 1) num_threads(team_size(threads))
  for (std::ptrdiff_t r = 0; r < std::ptrdiff_t(run_count); ++r) {
    Run& run = runs[std::size_t(r)];
    const std::uint32_t v_begin = std::uint32_t(nv * std::size_t(r) / run_count);
    const std::uint32_t v_end = std::uint32_t(nv * std::size_t(r + 1) / run_count);
    std::vector<Half_edge> around;
    std::vector<std::uint32_t> link;
    for (std::uint32_t v = v_begin; v < v_end; ++v) {
      around.clear();
      for (std::uint32_t q = first[v]; q < first[v + 1]; ++q) {
        const std::uint32_t f = incident[q];
        if (q > first[v] && incident[q - 1] == f) continue;  // the same triangle at another corner
        const auto& tri = mesh.triangles[f];
        for (int c = 0; c < 3; ++c) {
          const std::uint32_t a = tri[c], b = tri[(c + 1) % 3];
          if (a == v && b >= v) around.push_back({b, f, a < b ? 1 : -1});
          else if (b == v && a > v) around.push_back({a, f, -1});
        }
      }
      std::sort(around.begin(), around.end(), [](const Half_edge& x, const Half_edge& y) {
        return x.other != y.other ? x.other < y.other : x.triangle < y.triangle;
      });
      for (std::size_t begin = 0; begin < around.size();) {
        std::size_t end = begin;
        int forward = 0;
        for (; end < around.size() && around[end].other == around[begin].other; ++end) {
          forward += around[end].forward;
          if (end > begin) run.joins.push_back({around[end].triangle, around[begin].triangle});
        }
        const int uses = int(end - begin);
        if (uses == 1) ++run.boundary;
        if (uses > 2) ++run.non_manifold_edges;
        if (uses == 2 && forward != 0) ++run.misoriented;
        run.edges.push_back({around[begin].triangle, uses});
        begin = end;
      }
      // Vertex manifoldness: the edges opposite v must form one connected link.
      if (first[v] == first[v + 1]) continue;
      link.clear();
      for (std::uint32_t q = first[v]; q < first[v + 1]; ++q)
        for (std::uint32_t w : mesh.triangles[incident[q]])
          if (w != v) link.push_back(w);
      std::sort(link.begin(), link.end());
      link.erase(std::unique(link.begin(), link.end()), link.end());
      Union_find link_sets(link.size());
      auto position = [&](std::uint32_t w) {
        return std::uint32_t(std::lower_bound(link.begin(), link.end(), w) - link.begin());
      };
      for (std::uint32_t q = first[v]; q < first[v + 1]; ++q) {
        std::uint32_t others[2], n = 0;
        for (std::uint32_t w : mesh.triangles[incident[q]])
          if (w != v && n < 2) others[n++] = w;
        if (n == 2) link_sets.join(position(others[0]), position(others[1]));
      }
      std::size_t roots = 0;
      for (std::uint32_t q = 0; q < link.size(); ++q) roots += link_sets.find(q) == q;
      if (roots != 1) ++run.non_manifold_vertices;
    }
  }
  std::vector<Edge> edges;
  edges.reserve(mesh.triangles.size() * 3 / 2 + 1);
  Union_find components(mesh.triangles.size());
  for (Run& run : runs) {
    t.boundary_edges += run.boundary;
    t.non_manifold_edges += run.non_manifold_edges;
    t.misoriented_edges += run.misoriented;
    t.non_manifold_vertices += run.non_manifold_vertices;
    edges.insert(edges.end(), run.edges.begin(), run.edges.end());
    for (const auto& pair : run.joins) components.join(pair[0], pair[1]);
    run = Run();
  }
  t.edges = edges.size();
  t.euler_characteristic = int(t.vertices) - int(t.edges) + int(t.triangles);
  // Components and their genus from χ = V − E + F = 2 − 2g (closed components).
  // Numbered in the order of their first triangles.
  std::vector<std::uint32_t> component_of_root(mesh.triangles.size(), ~0u);
  std::vector<std::uint32_t> component(mesh.triangles.size());
  for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f) {
    std::uint32_t& c = component_of_root[components.find(f)];
    if (c == ~0u) c = std::uint32_t(t.components++);
    component[f] = c;
  }
  std::vector<long> chi(t.components, 0);
  std::vector<char> open(t.components, 0);
  for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f) chi[component[f]] += 1;
  for (const Edge& e : edges) {
    chi[component[e.first_triangle]] -= 1;
    if (e.uses != 2) open[component[e.first_triangle]] = 1;
  }
  std::vector<long> vertex_component(nv, -1);
  for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f)
    for (std::uint32_t v : mesh.triangles[f])
      if (vertex_component[v] < 0) vertex_component[v] = long(component[f]), chi[component[f]] += 1;
  for (std::size_t c = 0; c < t.components; ++c)
    t.component_genus.push_back(open[c] || (2 - chi[c]) % 2 ? -1 : int((2 - chi[c]) / 2));
  return t;
}

}  // namespace mlsurf
