#include <mlsurf/internal/small_handles.h>

#include <mlsurf/internal/threads.h>
#include <mlsurf/internal/union_find.h>
#include <mlsurf/internal/vertex_corners.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace mlsurf::internal {

namespace {

constexpr std::uint32_t no_corner = ~std::uint32_t(0);

// Per corner c of triangle t (3t + c): the corner across the edge from
// corner c to corner c + 1 that holds the same vertex as corner c, and the
// one holding the vertex of corner c + 1; no_corner on a boundary edge (or
// one of three triangles or more).
struct Edge_neighbours {
  std::vector<std::uint32_t> same_start, same_end;
};

Edge_neighbours edge_neighbours(const Triangle_mesh& mesh) {
  const std::size_t corners = 3 * mesh.triangles.size();
  auto vertex = [&](std::size_t corner) { return mesh.triangles[corner / 3][corner % 3]; };
  auto next = [](std::size_t corner) { return std::uint32_t(corner / 3 * 3 + (corner % 3 + 1) % 3); };
  const Vertex_corners around(mesh);  // linear, unlike sorting the edges
  const std::vector<std::uint32_t>&first = around.first, &at = around.corners;
  Edge_neighbours n{std::vector<std::uint32_t>(corners, no_corner), std::vector<std::uint32_t>(corners, no_corner)};
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t a = 0; a < std::ptrdiff_t(corners); ++a) {
    const std::uint32_t u = vertex(std::size_t(a)), v = vertex(next(std::size_t(a)));
    std::uint32_t start = no_corner, end = no_corner;
    int found = 0;
    for (std::uint32_t k = first[v]; k < first[v + 1]; ++k) {  // the edge v → u: a consistent neighbour
      const std::uint32_t b = at[k];
      if (b / 3 != std::uint32_t(a) / 3 && vertex(next(b)) == u) start = next(b), end = b, ++found;
    }
    for (std::uint32_t k = first[u]; k < first[u + 1]; ++k) {  // the edge u → v again: a misoriented one
      const std::uint32_t b = at[k];
      if (b / 3 != std::uint32_t(a) / 3 && vertex(next(b)) == v) start = b, end = next(b), ++found;
    }
    if (found == 1) n.same_start[std::size_t(a)] = start, n.same_end[std::size_t(a)] = end;  // else open or non-manifold
  }
  return n;
}

// A patch's genus, and per boundary loop its component (a local triangle
// index) and a triangle of the mesh across it (no_corner on the mesh's own
// boundary).
struct Patch_topology {
  int genus = 0;
  struct Loop {
    std::uint32_t component, across;
  };
  std::vector<Loop> loops;
};

// patch_genus() with the mesh's edge neighbours; `local` (one entry per
// triangle of the mesh, all no_corner) is scratch, left as it came.
Patch_topology patch_topology(const Edge_neighbours& neighbours, const std::vector<std::uint32_t>& triangles,
                              std::vector<std::uint32_t>& local) {
  Patch_topology patch;
  const std::size_t faces = triangles.size();
  if (faces == 0) return patch;
  for (std::size_t t = 0; t < faces; ++t) local[triangles[t]] = std::uint32_t(t);
  Union_find corners(3 * faces), components(faces);
  struct Boundary_edge {
    std::uint32_t start, end, across;  // local corners at its ends, the mesh's triangle across
  };
  std::vector<Boundary_edge> boundary;
  long edge_count = 0;
  for (std::size_t t = 0; t < faces; ++t)
    for (std::uint32_t c = 0; c < 3; ++c) {
      const std::uint32_t corner = 3 * triangles[t] + c;
      const std::uint32_t start = std::uint32_t(3 * t) + c, end = std::uint32_t(3 * t) + (c + 1) % 3;
      const std::uint32_t across = neighbours.same_start[corner];
      const std::uint32_t other = across == no_corner ? no_corner : local[across / 3];
      if (other == no_corner) {  // a boundary edge of the patch
        ++edge_count;
        boundary.push_back({start, end, across == no_corner ? no_corner : across / 3});
      } else if (other > t) {  // an interior edge, met from its lower triangle: its corners are one fan's
        ++edge_count;
        corners.join(start, 3 * other + across % 3);
        const std::uint32_t across_end = neighbours.same_end[corner];
        corners.join(end, 3 * other + across_end % 3);
        components.join(std::uint32_t(t), other);
      }
    }
  for (std::uint32_t t : triangles) local[t] = no_corner;
  long vertex_count = 0, component_count = 0;
  for (std::uint32_t c = 0; c < 3 * faces; ++c) vertex_count += corners.find(c) == c;
  for (std::uint32_t t = 0; t < faces; ++t) component_count += components.find(t) == t;
  const long euler = vertex_count - edge_count + long(faces);
  // Each fan on the boundary has two boundary edges: joined, its loops.
  for (const Boundary_edge& e : boundary) corners.join(e.start, e.end);
  std::vector<std::pair<std::uint32_t, const Boundary_edge*>> by_loop;
  by_loop.reserve(boundary.size());
  for (const Boundary_edge& e : boundary) by_loop.push_back({corners.find(e.start), &e});
  std::sort(by_loop.begin(), by_loop.end(),
            [](const auto& a, const auto& b) { return a.first != b.first ? a.first < b.first : a.second < b.second; });
  for (std::size_t i = 0; i < by_loop.size(); ++i)
    if (i == 0 || by_loop[i].first != by_loop[i - 1].first)
      patch.loops.push_back({components.find(by_loop[i].second->start / 3), by_loop[i].second->across});
  patch.genus = int((2 * component_count - long(patch.loops.size()) - euler) / 2);
  return patch;
}

}  // namespace

int patch_genus(const Triangle_mesh& mesh, const std::vector<std::uint32_t>& triangles) {
  std::vector<std::uint32_t> local(mesh.triangles.size(), no_corner);
  return patch_topology(edge_neighbours(mesh), triangles, local).genus;
}

namespace {

constexpr long key_range = 1L << 21;

std::uint64_t block_key(long i, long j, long k) {
  return (std::uint64_t(i) << 42) | (std::uint64_t(j) << 21) | std::uint64_t(k);
}

std::array<long, 3> block_coordinates(std::uint64_t key) {
  return {long(key >> 42), long((key >> 21) & 0x1fffff), long(key & 0x1fffff)};
}

// The block at `key` moved by corner d (0..7) of the unit cube, times `sign`.
std::uint64_t offset_block(std::uint64_t key, int d, long sign) {
  const auto b = block_coordinates(key);
  return block_key(b[0] + sign * (d & 1), b[1] + sign * ((d >> 1) & 1), b[2] + sign * ((d >> 2) & 1));
}

// The surface in coarse pieces: each block's triangles joined across the
// edges they share, the pieces linked where an edge crosses between blocks.
// Whether a window's patch's loops meet outside it is read on these.
struct Surface_pieces {
  std::vector<std::uint32_t> of_triangle;  // piece of each triangle
  std::vector<std::uint64_t> block;        // block key of each piece
  std::vector<std::pair<std::uint32_t, std::uint32_t>> links;
};

Surface_pieces surface_pieces(const Edge_neighbours& neighbours,
                              const std::vector<std::pair<std::uint64_t, std::uint32_t>>& by_block) {
  const std::size_t count = by_block.size();
  std::vector<std::uint64_t> block_of(count);
  for (const auto& [key, t] : by_block) block_of[t] = key;
  Union_find joined(count);
  for (std::uint32_t t = 0; t < count; ++t)
    for (std::uint32_t c = 0; c < 3; ++c) {
      const std::uint32_t across = neighbours.same_start[3 * t + c];
      if (across != no_corner && block_of[across / 3] == block_of[t]) joined.join(t, across / 3);
    }
  Surface_pieces pieces;
  pieces.of_triangle.assign(count, no_corner);
  std::vector<std::uint32_t> piece_of_root(count, no_corner);
  for (std::uint32_t t = 0; t < count; ++t) {
    std::uint32_t& piece = piece_of_root[joined.find(t)];
    if (piece == no_corner) piece = std::uint32_t(pieces.block.size()), pieces.block.push_back(block_of[t]);
    pieces.of_triangle[t] = piece;
  }
  for (std::uint32_t t = 0; t < count; ++t)
    for (std::uint32_t c = 0; c < 3; ++c) {
      const std::uint32_t across = neighbours.same_start[3 * t + c];
      if (across == no_corner) continue;
      const std::uint32_t a = pieces.of_triangle[t], b = pieces.of_triangle[across / 3];
      if (a < b) pieces.links.push_back({a, b});
    }
  std::sort(pieces.links.begin(), pieces.links.end());
  pieces.links.erase(std::unique(pieces.links.begin(), pieces.links.end()), pieces.links.end());
  return pieces;
}

// Whether the patch of the window at `window` (its lowest block) closes a
// cycle with the rest of the surface: its components and the components
// of the surface outside it, joined by its loops, form a graph with a
// cycle (b − c_inside − c_outside + 1 > 0 where the surface is connected:
// the handles that cutting the window out would cut). `outside` is scratch.
bool loops_meet_outside(const Surface_pieces& pieces, std::uint64_t window, const Patch_topology& patch,
                        Union_find& outside) {
  const auto w = block_coordinates(window);
  auto in_window = [&](std::uint32_t piece) {
    const auto b = block_coordinates(pieces.block[piece]);
    for (int a = 0; a < 3; ++a)
      if (b[std::size_t(a)] < w[std::size_t(a)] || b[std::size_t(a)] > w[std::size_t(a)] + 1) return false;
    return true;
  };
  std::iota(outside.parent.begin(), outside.parent.end(), 0u);
  for (const auto& [a, b] : pieces.links)
    if (!in_window(a) && !in_window(b)) outside.join(a, b);
  // The graph of the loops: inside components (tagged by the top bit) and outside ones.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (const Patch_topology::Loop& loop : patch.loops)
    if (loop.across != no_corner)
      edges.push_back({loop.component | 0x80000000u, outside.find(pieces.of_triangle[loop.across])});
  std::vector<std::uint32_t> nodes;
  for (const auto& e : edges) nodes.push_back(e.first), nodes.push_back(e.second);
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  auto id = [&](std::uint32_t node) {
    return std::uint32_t(std::lower_bound(nodes.begin(), nodes.end(), node) - nodes.begin());
  };
  Union_find graph(nodes.size());
  for (const auto& e : edges) {
    const std::uint32_t a = graph.find(id(e.first)), b = graph.find(id(e.second));
    if (a == b) return true;  // this loop closes a cycle
    graph.join(a, b);
  }
  return false;
}

}  // namespace

int closed_mesh_genus(const Triangle_mesh& mesh) {
  Union_find parts(mesh.vertices.size());
  std::vector<char> used(mesh.vertices.size(), 0);
  for (const auto& t : mesh.triangles) {
    parts.join(t[0], t[1]), parts.join(t[1], t[2]);
    used[t[0]] = used[t[1]] = used[t[2]] = 1;
  }
  long components = 0, vertices = 0;
  for (std::uint32_t v = 0; v < mesh.vertices.size(); ++v)
    if (used[v]) ++vertices, components += parts.find(v) == v;
  return int(components - (vertices - long(mesh.triangles.size()) / 2) / 2);
}

Small_handles::Small_handles(const Triangle_mesh& mesh, double block, int threads) {
  if (mesh.triangles.empty() || mesh.vertices.empty() || !(block > 0)) return;
  double low[3], high[3];
  for (int a = 0; a < 3; ++a) low[a] = std::numeric_limits<double>::infinity(), high[a] = -low[a];
  for (const Point& p : mesh.vertices)
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(p[a])) return;  // no blocks to cut such a mesh into
      low[a] = std::min(low[a], p[a]), high[a] = std::max(high[a], p[a]);
    }
  for (int a = 0; a < 3; ++a)  // keys of 21 bits per axis, and a block of margin below
    block = std::max(block, (high[a] - low[a]) / double(key_range / 2));
  const Point origin(low[0] - block, low[1] - block, low[2] - block);
  block_ = block;

  // The triangles by the block of their centroid.
  const std::size_t count = mesh.triangles.size();
  std::vector<std::pair<std::uint64_t, std::uint32_t>> by_block(count);
  const Scoped_team_size team(threads);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t t = 0; t < std::ptrdiff_t(count); ++t) {
    const auto& tri = mesh.triangles[std::size_t(t)];
    const Point& a = mesh.vertices[tri[0]];
    const Point& b = mesh.vertices[tri[1]];
    const Point& c = mesh.vertices[tri[2]];
    const double centroid[3] = {(a.x() + b.x() + c.x()) / 3, (a.y() + b.y() + c.y()) / 3, (a.z() + b.z() + c.z()) / 3};
    long at[3];
    for (int axis = 0; axis < 3; ++axis)
      at[axis] = std::clamp(long(std::floor((centroid[axis] - origin[axis]) / block)), 0L, key_range - 1);
    by_block[std::size_t(t)] = {block_key(at[0], at[1], at[2]), std::uint32_t(t)};
  }
  std::sort(by_block.begin(), by_block.end());
  std::vector<std::uint64_t> blocks;  // distinct, sorted
  std::vector<std::size_t> first;     // where each begins in by_block
  for (std::size_t t = 0; t < count; ++t)
    if (t == 0 || by_block[t].first != by_block[t - 1].first) blocks.push_back(by_block[t].first), first.push_back(t);
  first.push_back(count);

  // Every window of 2×2×2 blocks with a triangle, by its lowest block.
  std::vector<std::uint64_t> windows;
  for (std::uint64_t key : blocks)
    for (int d = 0; d < 8; ++d) windows.push_back(offset_block(key, d, -1));
  std::sort(windows.begin(), windows.end());
  windows.erase(std::unique(windows.begin(), windows.end()), windows.end());
  std::vector<char> holds(windows.size(), 0);
  const Edge_neighbours neighbours = edge_neighbours(mesh);
  const Surface_pieces pieces = surface_pieces(neighbours, by_block);
#pragma omp parallel
  {
    std::vector<std::uint32_t> triangles, local(count, no_corner);
    Union_find outside(pieces.block.size());
#pragma omp for schedule(dynamic, 16)
    for (std::ptrdiff_t w = 0; w < std::ptrdiff_t(windows.size()); ++w) {
      const std::uint64_t key = windows[std::size_t(w)];
      triangles.clear();
      for (int d = 0; d < 8; ++d) {
        const std::uint64_t b = offset_block(key, d, 1);
        const auto at = std::lower_bound(blocks.begin(), blocks.end(), b);
        if (at == blocks.end() || *at != b) continue;
        const std::size_t s = std::size_t(at - blocks.begin());
        for (std::size_t t = first[s]; t < first[s + 1]; ++t) triangles.push_back(by_block[t].second);
      }
      const Patch_topology patch = patch_topology(neighbours, triangles, local);
      // A handle within the window, or a tube through it whose ends meet
      // outside (a bridge between two sheets): only a component with two
      // loops or more can be part of a cycle.
      bool tube = false;
      for (std::size_t l = 1; l < patch.loops.size() && !tube; ++l)
        for (std::size_t m = 0; m < l && !tube; ++m) tube = patch.loops[l].component == patch.loops[m].component;
      holds[std::size_t(w)] = patch.genus > 0 || (tube && loops_meet_outside(pieces, key, patch, outside));
    }
  }
  for (std::size_t w = 0; w < windows.size(); ++w) {
    if (!holds[w]) continue;
    const auto b = block_coordinates(windows[w]);
    windows_.push_back(Point(origin.x() + double(b[0]) * block, origin.y() + double(b[1]) * block,
                             origin.z() + double(b[2]) * block));
  }
}

}  // namespace mlsurf::internal
