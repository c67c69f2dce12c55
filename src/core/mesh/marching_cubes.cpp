#include <mlsurf/marching_cubes.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <mlsurf/internal/threads.h>

namespace mlsurf {

namespace {

// Corner c of a cell is at offset (c & 1, c >> 1 & 1, c >> 2 & 1).
// Edge e joins corners edge_corner[e][0] → edge_corner[e][1] along edge_axis[e].
struct Cube_tables {
  int edge_corner[12][2];
  int edge_axis[12];
  int edge_between[8][8];
  int face_corner[6][4];  // counter-clockwise seen from outside the cell
  int face_edge[6][4];    // face_edge[f][q] joins face_corner[f][q] and [q+1]
  int edge_faces[12][2];

  Cube_tables() {
    int e = 0;
    for (int a = 0; a < 8; ++a)
      for (int b = 0; b < 8; ++b) edge_between[a][b] = -1;
    for (int axis = 0; axis < 3; ++axis)
      for (int c = 0; c < 8; ++c)
        if (!(c >> axis & 1)) {
          edge_corner[e][0] = c, edge_corner[e][1] = c | (1 << axis), edge_axis[e] = axis;
          edge_between[c][c | (1 << axis)] = edge_between[c | (1 << axis)][c] = e;
          ++e;
        }
    int f = 0;
    for (int axis = 0; axis < 3; ++axis)
      for (int side = 0; side < 2; ++side, ++f) {
        // The four corners with bit `axis` == side, in a cycle.
        const int u = (axis + 1) % 3, v = (axis + 2) % 3, base = side << axis;
        int cycle[4] = {base, base | (1 << u), base | (1 << u) | (1 << v), base | (1 << v)};
        // (u, v, axis) is right-handed, so this cycle turns about +axis;
        // outward is +axis on side 1, −axis on side 0.
        if (side == 0) std::swap(cycle[1], cycle[3]);
        for (int q = 0; q < 4; ++q) face_corner[f][q] = cycle[q];
        for (int q = 0; q < 4; ++q) face_edge[f][q] = edge_between[cycle[q]][cycle[(q + 1) % 4]];
      }
    int count[12] = {};
    for (f = 0; f < 6; ++f)
      for (int q = 0; q < 4; ++q) {
        const int edge = face_edge[f][q];
        edge_faces[edge][count[edge]++] = f;
      }
  }

  bool share_face(int a, int b) const {
    for (int p : edge_faces[a])
      for (int q : edge_faces[b])
        if (p == q) return true;
    return false;
  }
};

const Cube_tables& tables() {
  static const Cube_tables t;
  return t;
}

// What one run of bricks yields: vertices with the grid edge each lies on
// when that edge lies on a face between bricks (no_edge for the others, and
// for a loop's centre vertex: no other run has them), and triangles over
// those vertices.
struct Piece {
  static constexpr std::uint64_t no_edge = ~std::uint64_t(0);
  Triangle_mesh mesh;
  std::vector<std::uint64_t> edges;
};

class Extractor {
 public:
  Extractor(const Grid_values& values, double iso) : values_(values), grid_(values.grid()), iso_(iso) {}

  // Meshes the cells of bricks [first, last) in slot order.
  Piece run(std::size_t first, std::size_t last) {
    constexpr int B = Grid_values::brick;
    for (std::size_t s = first; s < last; ++s) {
      const auto b = values_.brick_coordinates(s);
      brick_ = values_.brick_values(s);
      for (int a = 0; a < 3; ++a) origin_[a] = b[a] * B;
      ++brick_stamp_;
      // Where the brick's own nodes share one sign, only its cells on the
      // +1 faces, which read the next bricks' nodes, can hold the surface.
      const bool uniform = one_sign(brick_);
      for (int lk = 0; lk < B; ++lk)
        for (int lj = 0; lj < B; ++lj)
          for (int li = uniform && lk < B - 1 && lj < B - 1 ? B - 1 : 0; li < B; ++li)
            cell(b[0] * B + li, b[1] * B + lj, b[2] * B + lk, li, lj, lk);
    }
    return std::move(piece_);
  }

 private:
  // All of a brick's values on one side of iso (as cell() tells them), none NaN.
  bool one_sign(const float* values) const {
    int below = 0, above = 0;
    for (int q = 0; q < Grid_values::brick_nodes; ++q) {
      const double v = double(values[q]) - iso_;
      below += v < 0, above += v >= 0;
    }
    return below == Grid_values::brick_nodes || above == Grid_values::brick_nodes;
  }

  // The value at corner c of cell (i,j,k), read from the current brick when
  // the cell lies inside it (7 of 8 cells along each axis), else looked up.
  bool corner_value(int i, int j, int k, int li, int lj, int lk, int c, float& x) const {
    constexpr int B = Grid_values::brick;
    const int di = c & 1, dj = c >> 1 & 1, dk = c >> 2 & 1;
    if (li + di < B && lj + dj < B && lk + dk < B) {
      x = brick_[Grid_values::local_index(li + di, lj + dj, lk + dk)];
      return true;
    }
    return values_.value(i + di, j + dj, k + dk, x);
  }

  void cell(int i, int j, int k, int li, int lj, int lk) {
    if (i >= grid_.cells[0] || j >= grid_.cells[1] || k >= grid_.cells[2]) return;
    const Cube_tables& t = tables();
    double v[8];
    int inside = 0;
    for (int c = 0; c < 8; ++c) {
      float x;
      if (!corner_value(i, j, k, li, lj, lk, c, x) || std::isnan(x)) return;
      v[c] = double(x) - iso_;
      if (v[c] < 0) inside |= 1 << c;
    }
    if (inside == 0 || inside == 255) return;

    // next[e]: the contour segment on some face that starts at edge e's
    // vertex ends at next[e]. Segments run with the inside on their left.
    int next[12];
    std::fill(next, next + 12, -1);
    for (int f = 0; f < 6; ++f) {
      int exits[2], entries[2], n_exit = 0, n_entry = 0;
      for (int q = 0; q < 4; ++q) {
        const bool a_in = inside >> t.face_corner[f][q] & 1, b_in = inside >> t.face_corner[f][(q + 1) % 4] & 1;
        if (a_in && !b_in) exits[n_exit++] = q;
        if (!a_in && b_in) entries[n_entry++] = q;
      }
      if (n_exit == 1) {
        next[t.face_edge[f][exits[0]]] = t.face_edge[f][entries[0]];
      } else if (n_exit == 2) {
        // Ambiguous face: inside corners alternate. The bilinear interpolant's
        // saddle decides whether the inside corners are joined across it.
        const double a = v[t.face_corner[f][0]], b = v[t.face_corner[f][1]], c = v[t.face_corner[f][2]],
                     d = v[t.face_corner[f][3]];
        const double denominator = a + c - b - d;
        const double saddle = denominator != 0 ? (a * c - b * d) / denominator : (a + b + c + d) / 4;
        const bool join_inside = saddle < 0;
        for (int x = 0; x < 2; ++x) {
          // Joined: an exit runs to the next entry in cycle order (cutting off
          // the outside corner between them); separated: to the previous one.
          const int q = exits[x];
          int target = -1;
          for (int step = 1; step <= 3 && target < 0; ++step) {
            const int r = join_inside ? (q + step) % 4 : (q + 4 - step) % 4;
            for (int y = 0; y < 2; ++y)
              if (entries[y] == r) target = r;
          }
          next[t.face_edge[f][q]] = t.face_edge[f][target];
        }
      }
    }
    bool used[12] = {};
    int loop[12];
    for (int start = 0; start < 12; ++start) {
      if (next[start] < 0 || used[start]) continue;
      int n = 0;
      for (int e = start; !used[e]; e = next[e]) used[e] = true, loop[n++] = e;
      emit_loop(i, j, k, v, loop, n);
    }
  }

  // Triangulates one closed loop of edge vertices.
  void emit_loop(int i, int j, int k, const double* v, const int* loop, int n) {
    const Cube_tables& t = tables();
    std::uint32_t ids[12];
    for (int q = 0; q < n; ++q) ids[q] = edge_vertex(i, j, k, v, loop[q]);
    if (n == 3) {
      add(ids[0], ids[1], ids[2]);
      return;
    }
    for (int apex = 0; apex < n; ++apex) {
      bool safe = true;
      for (int q = 2; q < n - 1 && safe; ++q) safe = !t.share_face(loop[apex], loop[(apex + q) % n]);
      if (!safe) continue;
      for (int q = 1; q < n - 1; ++q) add(ids[apex], ids[(apex + q) % n], ids[(apex + q + 1) % n]);
      return;
    }
    // No safe fan: a vertex at the loop's centre keeps every new edge inside this cell.
    double c[3] = {0, 0, 0};
    for (int q = 0; q < n; ++q)
      for (int a = 0; a < 3; ++a) c[a] += piece_.mesh.vertices[ids[q]][a] / n;
    const std::uint32_t centre = std::uint32_t(piece_.mesh.vertices.size());
    piece_.mesh.vertices.emplace_back(c[0], c[1], c[2]);
    piece_.edges.push_back(Piece::no_edge);
    for (int q = 0; q < n; ++q) add(centre, ids[q], ids[(q + 1) % n]);
  }

  void add(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    // Loops turn with the inside on their left seen from outside the cell,
    // which makes them clockwise seen from the outside of the surface.
    piece_.mesh.triangles.push_back({a, c, b});
  }

  // The vertex on edge e of cell (i, j, k), made the first time a cell asks.
  // An edge off the faces between bricks has all its cells in this brick:
  // a table of the brick's edges finds it. The others go through the map
  // (they are a quarter: a hash map for every vertex was most of the time).
  std::uint32_t edge_vertex(int i, int j, int k, const double* v, int e) {
    const Cube_tables& t = tables();
    constexpr int B = Grid_values::brick;
    const int c0 = t.edge_corner[e][0], c1 = t.edge_corner[e][1], axis = t.edge_axis[e];
    const long g[3] = {i + (c0 & 1), j + (c0 >> 1 & 1), k + (c0 >> 2 & 1)};
    bool on_brick_face = false;
    for (int a = 0; a < 3; ++a) on_brick_face |= a != axis && g[a] % B == 0;
    std::uint32_t* id = nullptr;
    std::uint64_t key = Piece::no_edge;
    if (on_brick_face) {
      key = ((std::uint64_t(g[2]) * std::uint64_t(grid_.cells[1] + 1) + std::uint64_t(g[1])) *
                 std::uint64_t(grid_.cells[0] + 1) + std::uint64_t(g[0])) * 3 + std::uint64_t(axis);
      auto [it, fresh] = vertex_of_edge_.try_emplace(key, std::uint32_t(piece_.mesh.vertices.size()));
      if (!fresh) return it->second;
      id = &it->second;
    } else {
      const std::size_t slot =
          ((std::size_t(g[2] - origin_[2]) * (B + 1) + std::size_t(g[1] - origin_[1])) * (B + 1) +
           std::size_t(g[0] - origin_[0])) * 3 + std::size_t(axis);
      if (edge_stamp_[slot] == brick_stamp_) return edge_id_[slot];
      edge_stamp_[slot] = brick_stamp_;
      id = &edge_id_[slot];
    }
    *id = std::uint32_t(piece_.mesh.vertices.size());
    const double s = std::clamp(v[c0] / (v[c0] - v[c1]), 1e-3, 1 - 1e-3);
    const Point a = grid_.node(g[0], g[1], g[2]);
    const Vector step = grid_.cell_size[axis] * grid_.axes[axis];
    piece_.mesh.vertices.push_back(a + s * step);
    piece_.edges.push_back(key);
    return *id;
  }

  const Grid_values& values_;
  const Grid_3& grid_;
  double iso_;
  const float* brick_ = nullptr;
  Piece piece_;
  std::unordered_map<std::uint64_t, std::uint32_t> vertex_of_edge_;  // edges on faces between bricks
  // The current brick's other edges: (B + 1)³ nodes × 3 axes, valid where
  // their stamp is the brick's.
  static constexpr std::size_t brick_edges = std::size_t(Grid_values::brick + 1) * (Grid_values::brick + 1) *
                                             (Grid_values::brick + 1) * 3;
  int origin_[3] = {0, 0, 0};
  std::uint32_t brick_stamp_ = 0;
  std::vector<std::uint32_t> edge_stamp_ = std::vector<std::uint32_t>(brick_edges, 0);
  std::vector<std::uint32_t> edge_id_ = std::vector<std::uint32_t>(brick_edges, 0);
};

// The joined mesh's vertex of each edge on a face between runs, first come
// first kept: open addressing with linear probing (std::unordered_map made
// the serial join a third of the stage on the 1M-point sample at 512).
class Edge_vertices {
 public:
  explicit Edge_vertices(std::size_t edges) {
    int bits = 1;
    while ((std::size_t(1) << bits) < 2 * edges) ++bits;
    shift_ = 64 - bits;
    keys_.assign(std::size_t(1) << bits, Piece::no_edge);
    ids_.resize(keys_.size());
  }
  // The vertex of `edge`, made `id` when it has none yet.
  std::uint32_t find_or_add(std::uint64_t edge, std::uint32_t id) {
    const std::size_t mask = keys_.size() - 1;
    for (std::size_t h = std::size_t((edge * 0x9E3779B97F4A7C15ull) >> shift_);; h = (h + 1) & mask) {
      if (keys_[h] == edge) return ids_[h];
      if (keys_[h] == Piece::no_edge) {
        keys_[h] = edge, ids_[h] = id;
        return id;
      }
    }
  }

 private:
  int shift_ = 63;
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> ids_;
};

}  // namespace

Triangle_mesh marching_cubes(const Grid_values& values, double iso, int threads) {
  // Runs of bricks are meshed in parallel, then joined in slot order, each
  // edge's vertex kept where it first appears: the same vertices, in the same
  // order, as one pass over all bricks.
  constexpr std::size_t bricks_per_piece = 32;
  const std::size_t bricks = values.brick_count();
  const std::ptrdiff_t pieces = std::ptrdiff_t((bricks + bricks_per_piece - 1) / bricks_per_piece);
  std::vector<Piece> piece(static_cast<std::size_t>(pieces));
#pragma omp parallel for schedule(dynamic, 1) num_threads(team_size(threads))
  for (std::ptrdiff_t p = 0; p < pieces; ++p) {
    const std::size_t first = std::size_t(p) * bricks_per_piece;
    piece[std::size_t(p)] = Extractor(values, iso).run(first, std::min(bricks, first + bricks_per_piece));
  }
  // In slot order, each run's vertices numbered: a new number for a vertex
  // first seen, an earlier run's for one on a shared edge. A run's own
  // vertices are those numbered from its first new number on.
  std::size_t shared = 0;
  for (const Piece& part : piece)
    for (std::uint64_t edge : part.edges) shared += edge != Piece::no_edge;
  Edge_vertices edge_vertices(shared);
  std::vector<std::vector<std::uint32_t>> id(piece.size());
  std::vector<std::uint32_t> first_new(piece.size());
  std::vector<std::size_t> first_triangle(piece.size() + 1, 0);
  std::uint32_t next = 0;
  for (std::size_t p = 0; p < piece.size(); ++p) {
    const Piece& part = piece[p];
    first_new[p] = next;
    id[p].resize(part.mesh.vertices.size());
    for (std::size_t q = 0; q < id[p].size(); ++q) {
      const std::uint64_t edge = part.edges[q];
      id[p][q] = edge == Piece::no_edge ? next : edge_vertices.find_or_add(edge, next);
      next += id[p][q] == next;
    }
    first_triangle[p + 1] = first_triangle[p] + part.mesh.triangles.size();
  }
  // Then every run copied into its place at once.
  Triangle_mesh mesh;
  mesh.vertices.resize(next);
  mesh.triangles.resize(first_triangle.back());
#pragma omp parallel for schedule(dynamic, 1) num_threads(team_size(threads))
  for (std::ptrdiff_t p = 0; p < pieces; ++p) {
    Piece& part = piece[std::size_t(p)];
    const std::vector<std::uint32_t>& ids = id[std::size_t(p)];
    for (std::size_t q = 0; q < ids.size(); ++q)
      if (ids[q] >= first_new[std::size_t(p)]) mesh.vertices[ids[q]] = part.mesh.vertices[q];
    std::size_t f = first_triangle[std::size_t(p)];
    for (const auto& t : part.mesh.triangles) mesh.triangles[f++] = {ids[t[0]], ids[t[1]], ids[t[2]]};
    part = Piece();  // release as we go
  }
  return mesh;
}

}  // namespace mlsurf
