#include <mlsurf/internal/small_handles.h>

#include <mlsurf/internal/threads.h>
#include <mlsurf/internal/union_find.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace mlsurf::internal {

namespace {

// Per corner c of triangle t (3t + c): the corner across the edge from
// corner c to corner c + 1 that holds the same vertex as corner c, and the
// one holding the vertex of corner c + 1; no_corner on a boundary edge.
constexpr std::uint32_t no_corner = ~std::uint32_t(0);

struct Edge_neighbours {
  std::vector<std::uint32_t> same_start, same_end;
};

Edge_neighbours edge_neighbours(const Triangle_mesh& mesh) {
  const std::size_t corners = 3 * mesh.triangles.size();
  struct Half_edge {
    std::uint32_t low, high, corner;
  };
  std::vector<Half_edge> edges(corners);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (std::uint32_t c = 0; c < 3; ++c) {
      const std::uint32_t u = mesh.triangles[t][c], v = mesh.triangles[t][(c + 1) % 3];
      edges[3 * t + c] = {std::min(u, v), std::max(u, v), std::uint32_t(3 * t + c)};
    }
  std::sort(edges.begin(), edges.end(), [](const Half_edge& a, const Half_edge& b) {
    return a.low != b.low ? a.low < b.low : a.high != b.high ? a.high < b.high : a.corner < b.corner;
  });
  Edge_neighbours n{std::vector<std::uint32_t>(corners, no_corner), std::vector<std::uint32_t>(corners, no_corner)};
  auto vertex = [&](std::uint32_t corner) { return mesh.triangles[corner / 3][corner % 3]; };
  auto next = [](std::uint32_t corner) { return corner / 3 * 3 + (corner % 3 + 1) % 3; };
  for (std::size_t i = 0; i + 1 < corners; ++i) {
    if (edges[i].low != edges[i + 1].low || edges[i].high != edges[i + 1].high) continue;
    if (i + 2 < corners && edges[i + 2].low == edges[i].low && edges[i + 2].high == edges[i].high)
      continue;  // an edge of three or more triangles: no surface across it
    const std::uint32_t a = edges[i].corner, b = edges[i + 1].corner;
    const bool flipped = vertex(a) == vertex(next(b));  // b runs the other way (a consistent orientation)
    n.same_start[a] = flipped ? next(b) : b, n.same_end[a] = flipped ? b : next(b);
    n.same_start[b] = flipped ? next(a) : a, n.same_end[b] = flipped ? a : next(a);
  }
  return n;
}

// patch_genus() with the mesh's edge neighbours; `local` (one entry per
// triangle of the mesh, all no_corner) is scratch, left as it came.
int patch_genus(const Edge_neighbours& neighbours, const std::vector<std::uint32_t>& triangles,
                std::vector<std::uint32_t>& local) {
  const std::size_t faces = triangles.size();
  if (faces == 0) return 0;
  for (std::size_t t = 0; t < faces; ++t) local[triangles[t]] = std::uint32_t(t);
  Union_find corners(3 * faces), components(faces);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> boundary;  // local corners at a boundary edge's ends
  long edge_count = 0;
  for (std::size_t t = 0; t < faces; ++t)
    for (std::uint32_t c = 0; c < 3; ++c) {
      const std::uint32_t corner = 3 * triangles[t] + c;
      const std::uint32_t start = std::uint32_t(3 * t) + c, end = std::uint32_t(3 * t) + (c + 1) % 3;
      const std::uint32_t across = neighbours.same_start[corner];
      const std::uint32_t other = across == no_corner ? no_corner : local[across / 3];
      if (other == no_corner) {  // a boundary edge of the patch
        ++edge_count;
        boundary.push_back({start, end});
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
  for (const auto& e : boundary) corners.join(e.first, e.second);
  std::vector<std::uint32_t> loop_roots;
  loop_roots.reserve(boundary.size());
  for (const auto& e : boundary) loop_roots.push_back(corners.find(e.first));
  std::sort(loop_roots.begin(), loop_roots.end());
  const long loops = long(std::unique(loop_roots.begin(), loop_roots.end()) - loop_roots.begin());
  return int((2 * component_count - loops - euler) / 2);
}

}  // namespace

int patch_genus(const Triangle_mesh& mesh, const std::vector<std::uint32_t>& triangles) {
  std::vector<std::uint32_t> local(mesh.triangles.size(), no_corner);
  return patch_genus(edge_neighbours(mesh), triangles, local);
}

namespace {

constexpr long key_range = 1L << 21;

std::uint64_t block_key(long i, long j, long k) {
  return (std::uint64_t(i) << 42) | (std::uint64_t(j) << 21) | std::uint64_t(k);
}

}  // namespace

Small_handles::Small_handles(const Triangle_mesh& mesh, double block, int threads) : block_(block) {
  if (mesh.triangles.empty() || mesh.vertices.empty() || !(block > 0)) return;
  double low[3], high[3];
  for (int a = 0; a < 3; ++a) low[a] = std::numeric_limits<double>::infinity(), high[a] = -low[a];
  for (const Point& p : mesh.vertices)
    for (int a = 0; a < 3; ++a) low[a] = std::min(low[a], p[a]), high[a] = std::max(high[a], p[a]);
  for (int a = 0; a < 3; ++a)  // keys of 21 bits per axis, and a block of margin below
    block_ = std::max(block_, (high[a] - low[a]) / double(key_range / 2));
  origin_ = Point(low[0] - block_, low[1] - block_, low[2] - block_);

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
    const auto at = block_of(Point((a.x() + b.x() + c.x()) / 3, (a.y() + b.y() + c.y()) / 3, (a.z() + b.z() + c.z()) / 3));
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
  for (std::uint64_t key : blocks) {
    const long i = long(key >> 42), j = long((key >> 21) & 0x1fffff), k = long(key & 0x1fffff);
    for (int d = 0; d < 8; ++d) windows.push_back(block_key(i - (d & 1), j - ((d >> 1) & 1), k - ((d >> 2) & 1)));
  }
  std::sort(windows.begin(), windows.end());
  windows.erase(std::unique(windows.begin(), windows.end()), windows.end());
  std::vector<char> holds(windows.size(), 0);
  const Edge_neighbours neighbours = edge_neighbours(mesh);
#pragma omp parallel
  {
    std::vector<std::uint32_t> triangles, local(count, no_corner);
#pragma omp for schedule(dynamic, 16)
    for (std::ptrdiff_t w = 0; w < std::ptrdiff_t(windows.size()); ++w) {
      const std::uint64_t key = windows[std::size_t(w)];
      const long i = long(key >> 42), j = long((key >> 21) & 0x1fffff), k = long(key & 0x1fffff);
      triangles.clear();
      for (int d = 0; d < 8; ++d) {
        const std::uint64_t b = block_key(i + (d & 1), j + ((d >> 1) & 1), k + ((d >> 2) & 1));
        const auto at = std::lower_bound(blocks.begin(), blocks.end(), b);
        if (at == blocks.end() || *at != b) continue;
        const std::size_t s = std::size_t(at - blocks.begin());
        for (std::size_t t = first[s]; t < first[s + 1]; ++t) triangles.push_back(by_block[t].second);
      }
      holds[std::size_t(w)] = patch_genus(neighbours, triangles, local) > 0;
    }
  }
  for (std::size_t w = 0; w < windows.size(); ++w) {
    if (!holds[w]) continue;
    ++windows_;
    const std::uint64_t key = windows[w];
    const long i = long(key >> 42), j = long((key >> 21) & 0x1fffff), k = long(key & 0x1fffff);
    for (int d = 0; d < 8; ++d) marked_.push_back(block_key(i + (d & 1), j + ((d >> 1) & 1), k + ((d >> 2) & 1)));
  }
  std::sort(marked_.begin(), marked_.end());
  marked_.erase(std::unique(marked_.begin(), marked_.end()), marked_.end());
}

std::array<long, 3> Small_handles::block_of(const Point& x) const {
  std::array<long, 3> at;
  for (int a = 0; a < 3; ++a) {
    const double b = std::floor((x[a] - origin_[a]) / block_);
    at[std::size_t(a)] = b < 0 ? -1 : b >= double(key_range) ? key_range : long(b);
  }
  return at;
}

bool Small_handles::marked(long i, long j, long k) const {
  if (i < 0 || j < 0 || k < 0 || i >= key_range || j >= key_range || k >= key_range) return false;
  return std::binary_search(marked_.begin(), marked_.end(), block_key(i, j, k));
}

double Small_handles::distance_to_block(const Point& x, long i, long j, long k) const {
  const long at[3] = {i, j, k};
  double squared = 0;
  for (int a = 0; a < 3; ++a) {
    const double lo = origin_[a] + double(at[a]) * block_, hi = lo + block_;
    const double d = x[a] < lo ? lo - x[a] : x[a] > hi ? x[a] - hi : 0.0;
    squared += d * d;
  }
  return std::sqrt(squared);
}

double Small_handles::weight(const Point& x, double ramp) const {
  if (marked_.empty()) return 0;
  const auto b = block_of(x);
  if (marked(b[0], b[1], b[2])) return 1;
  if (!(ramp > 0)) return 0;
  double nearest = std::numeric_limits<double>::infinity();
  for (long i = b[0] - 1; i <= b[0] + 1; ++i)
    for (long j = b[1] - 1; j <= b[1] + 1; ++j)
      for (long k = b[2] - 1; k <= b[2] + 1; ++k)
        if (marked(i, j, k)) nearest = std::min(nearest, distance_to_block(x, i, j, k));
  return std::max(0.0, 1 - nearest / ramp);
}

bool Small_handles::near(const Point& lo, const Point& hi, double ramp) const {
  if (marked_.empty()) return false;
  const auto from = block_of(Point(lo.x() - ramp, lo.y() - ramp, lo.z() - ramp));
  const auto to = block_of(Point(hi.x() + ramp, hi.y() + ramp, hi.z() + ramp));
  for (long i = from[0]; i <= to[0]; ++i)
    for (long j = from[1]; j <= to[1]; ++j)
      for (long k = from[2]; k <= to[2]; ++k) {
        if (!marked(i, j, k)) continue;
        const long at[3] = {i, j, k};
        double squared = 0;  // between the box and the block
        for (int a = 0; a < 3; ++a) {
          const double b_lo = origin_[a] + double(at[a]) * block_, b_hi = b_lo + block_;
          const double d = hi[a] < b_lo ? b_lo - hi[a] : lo[a] > b_hi ? lo[a] - b_hi : 0.0;
          squared += d * d;
        }
        if (squared <= ramp * ramp) return true;
      }
  return false;
}

}  // namespace mlsurf::internal
