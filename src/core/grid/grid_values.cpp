#include <mlsurf/error.h>
#include <mlsurf/internal/grid_values.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstring>
#include <utility>
#include <cmath>
#include <limits>

#include <mlsurf/internal/threads.h>

namespace mlsurf {

void Grid_values::allocate(std::vector<std::uint64_t> keys) { allocate(std::move(keys), {}); }

void Grid_values::allocate(std::vector<std::uint64_t> keys, const std::vector<std::pair<std::uint64_t, float>>& uniform) {
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  std::vector<std::pair<std::uint64_t, float>> constant = uniform;
  std::sort(constant.begin(), constant.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  const std::size_t dense = keys.size();
  keys_.clear();
  keys_.reserve(dense + constant.size());
  for (std::size_t d = 0, c = 0; d < dense || c < constant.size();)
    keys_.push_back(c == constant.size() || (d < dense && keys[d] < constant[c].first) ? keys[d++] : constant[c++].first);
  for (std::size_t s = 1; s < keys_.size(); ++s)
    if (keys_[s] == keys_[s - 1]) throw Error("Grid_values::allocate: a brick is both uniform and not, or uniform twice");
  keys.clear();
  keys.shrink_to_fit();
  int bits = 1;
  while ((std::size_t(1) << bits) < 2 * keys_.size()) ++bits;
  hash_shift_ = 64 - bits;
  table_keys_.assign(std::size_t(1) << bits, no_key);
  table_slots_.assign(table_keys_.size(), 0);
  const std::size_t mask = table_keys_.size() - 1;
  for (std::size_t s = 0; s < keys_.size(); ++s) {
    std::size_t h = home(keys_[s]);
    while (table_keys_[h] != no_key) h = (h + 1) & mask;
    table_keys_[h] = keys_[s], table_slots_[h] = std::uint32_t(s);
  }
  // Each slot's storage: a brick of values in slot order, or a shared
  // brick of its uniform value.
  if (keys_.size() >= uniform_bit) throw Error("Grid_values: too many bricks");
  storage_.resize(keys_.size());
  constants_.clear();
  std::vector<float> distinct;
  std::size_t next_dense = 0, c = 0;
  for (std::size_t s = 0; s < keys_.size(); ++s) {
    if (c < constant.size() && constant[c].first == keys_[s]) {
      const float v = constant[c++].second;
      std::size_t d = 0;  // by bits, so a NaN or −0 has a brick of its own
      while (d < distinct.size() && std::memcmp(&distinct[d], &v, sizeof v) != 0) ++d;
      if (d == distinct.size()) {
        distinct.push_back(v);
        constants_.insert(constants_.end(), brick_nodes, v);
      }
      storage_[s] = uniform_bit | std::uint32_t(d);
    } else {
      storage_[s] = std::uint32_t(next_dense++);
    }
  }
  uniform_count_ = constant.size();
  values_.assign(dense * brick_nodes, std::numeric_limits<float>::quiet_NaN());
}

void Grid_values::make_writable(std::size_t slot) {
  if (!is_uniform(slot)) return;
  const float* constant = std::as_const(*this).brick_values(slot);
  const std::size_t at = values_.size() / brick_nodes;
  values_.insert(values_.end(), constant, constant + brick_nodes);
  storage_[slot] = std::uint32_t(at);
  --uniform_count_;
}

void Grid_values::allocate_all() {
  const auto n = brick_counts();
  std::vector<std::uint64_t> keys;
  keys.reserve(std::size_t(n[0]) * n[1] * n[2]);
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k) keys.push_back(brick_key(i, j, k));
  allocate(std::move(keys));
}

long Grid_values::slot(int bi, int bj, int bk) const {
  if (bi < 0 || bj < 0 || bk < 0) return -1;
  if (keys_.empty()) return -1;
  const std::uint64_t key = brick_key(bi, bj, bk);
  const std::size_t mask = table_keys_.size() - 1;
  for (std::size_t h = home(key);; h = (h + 1) & mask) {
    const std::uint64_t k = table_keys_[h];
    if (k == key) return long(table_slots_[h]);
    if (k == no_key) return -1;
  }
}

bool Grid_values::value(int i, int j, int k, float& v) const {
  if (i < 0 || j < 0 || k < 0 || i > grid_.cells[0] || j > grid_.cells[1] || k > grid_.cells[2]) return false;
  const long s = slot(i / brick, j / brick, k / brick);
  if (s < 0) return false;
  v = brick_values(std::size_t(s))[local_index(i % brick, j % brick, k % brick)];
  return true;
}

void Grid_values::set(int i, int j, int k, float v) {
  const long s = slot(i / brick, j / brick, k / brick);
  make_writable(std::size_t(s));
  brick_values(std::size_t(s))[local_index(i % brick, j % brick, k % brick)] = v;
}

void Grid_values::raise_boundary(float v) {
  for (std::size_t s = 0; s < keys_.size(); ++s) {
    const auto b = brick_coordinates(s);
    bool touches = false;  // a uniform brick gets values of its own only where a boundary node changes
    for (int a = 0; a < 3; ++a) touches |= b[a] == 0 || (b[a] + 1) * brick > grid_.cells[a];
    if (!touches) continue;
    if (is_uniform(s)) {
      const float x = std::as_const(*this).brick_values(s)[0];
      if (x > 0) continue;  // a positive node keeps its value
      make_writable(s);
    }
    float* values = brick_values(s);
    for (int lk = 0; lk < brick; ++lk)
      for (int lj = 0; lj < brick; ++lj)
        for (int li = 0; li < brick; ++li) {
          const int n[3] = {b[0] * brick + li, b[1] * brick + lj, b[2] * brick + lk};
          bool on_boundary = false;
          for (int a = 0; a < 3; ++a) on_boundary |= n[a] == 0 || n[a] == grid_.cells[a];
          float& x = values[local_index(li, lj, lk)];
          if (!on_boundary) continue;
          // An inside node here (a hole's closure that the grid's box cuts)
          // is mirrored, so the cut lies midway to the next node instead of
          // wherever the inside's values put it (bumps across a flat cut).
          if (x <= 0) x = std::max(-x, std::numeric_limits<float>::min());
          else if (!(x > 0)) x = v;  // NaN: never evaluated
        }
  }
}

namespace {

// A brick's nodes plus its +1 faces (shared with the next bricks), clipped
// to the grid: local coordinates 0..extent[a] on each axis.
constexpr int lattice = Grid_values::brick + 1;
enum : char { unknown = 0, exact = 1, proven = 2 };

// Per-thread buffers for fill_brick.
struct Scratch {
  double value[lattice * lattice * lattice];
  char state[lattice * lattice * lattice];
  std::vector<Point> xs;
  std::vector<double> out;
  std::vector<int> pending;  // lattice indices of xs
  std::vector<std::array<int, 6>> cubes, next;  // lo[3], hi[3] (Cube)
  // Values of the brick's own nodes donated by its neighbours (Shared_nodes).
  float gift[Grid_values::brick_nodes];
  bool has_gift[Grid_values::brick_nodes] = {};
  std::vector<std::uint16_t> gifted;                // the nodes whose has_gift is set
  std::vector<std::pair<std::uint16_t, float>> received, giving[8];  // giving[d]: for the +1 neighbour d
  std::size_t evaluated = 0;
};

int lattice_index(int x, int y, int z) { return (z * lattice + y) * lattice + x; }
std::array<int, 3> lattice_coordinates(int q) { return {q % lattice, q / lattice % lattice, q / (lattice * lattice)}; }

// What the bricks share while they fill: finished flags, the exact bits of
// their own nodes, and donations.
//
// A brick's +1 faces are nodes of up to seven neighbour bricks, which would
// evaluate most of them again (hound.off at 200: a third of all evaluations
// fell on those faces). A brick publishes each of its own nodes as it
// evaluates it exactly (the value, then its bit with release); a brick
// reaching such a node reads the value instead.
// Bricks run in decreasing key order, so the +1 neighbours are usually done.
// The values do not depend on which brick evaluates a node (every evaluation
// is rounded to float, as it is stored), so neither does any decision.
//
// With two threads the owner is often not done: the other thread holds it in
// its chunk, or is filling it (hound.off at 200: 3.3% more evaluations than
// with one). The brick that evaluated the owner's nodes then donates them,
// and the owner, before it evaluates what it requested, takes the donated
// values instead. A donation is only a cache of values: which nodes the
// owner requests, and so every decision, stays its own.
struct Shared_nodes {
  using Donation = std::vector<std::pair<std::uint16_t, float>>;  // (own node, value)
  explicit Shared_nodes(std::size_t bricks) : finished(bricks), exact(bricks), busy(bricks), donated(bricks) {}
  std::vector<std::atomic<bool>> finished;
  std::vector<std::array<std::atomic<std::uint64_t>, Grid_values::brick_nodes / 64>> exact;  // bit per own node
  std::vector<std::atomic<bool>> busy;  // a spin lock per brick's donations: held for a few stores
  std::vector<Donation> donated;

  // Hands `nodes` to brick `owner`, unless it is finished.
  void donate(std::size_t owner, const Donation& nodes) {
    if (finished[owner].load(std::memory_order_acquire)) return;
    while (busy[owner].exchange(true, std::memory_order_acquire)) {
    }
    donated[owner].insert(donated[owner].end(), nodes.begin(), nodes.end());
    busy[owner].store(false, std::memory_order_release);
  }
  // Moves what brick `slot` was given since the last call into `into`.
  void collect(std::size_t slot, Donation& into) {
    into.clear();
    while (busy[slot].exchange(true, std::memory_order_acquire)) {
    }
    std::swap(into, donated[slot]);
    busy[slot].store(false, std::memory_order_release);
  }
};

// A cube of the brick's lattice: lo[3] then hi[3]. Corner k takes hi on axis
// a where bit a of k is set.
using Cube = std::array<int, 6>;
int corner_coordinate(const Cube& c, int k, int a) { return k >> a & 1 ? c[3 + a] : c[a]; }
int corner_index(const Cube& c, int k) {
  return lattice_index(corner_coordinate(c, k, 0), corner_coordinate(c, k, 1), corner_coordinate(c, k, 2));
}

bool same_sign(const double* corner) {
  for (int k = 1; k < 8; ++k)
    if ((corner[k] < 0) != (corner[0] < 0)) return false;
  return true;
}

// The first of the cube's corners that proves the sign of f at `node`, or
// −1 (its distance |n − c| into *distance when asked): |f(c)| > L·|n − c|,
// so with |∇f| ≤ L, f has c's sign at the node. The
// proof is for the node alone, not for a cell around it (an earlier margin
// of L·h cost a third more evaluations on hound.off and changed no mesh):
// marching cubes reads signs at nodes only, and an edge whose proven node
// faces a node of the other sign is caught by evaluate_unsafe_nodes().
int proving_corner(const Grid_3& grid, const Cube& c, const double* corner, const int* node, double lipschitz,
                   double* distance = nullptr) {
  for (int k = 0; k < 8; ++k) {
    double d2 = 0;
    for (int a = 0; a < 3; ++a) d2 += CGAL::square((corner_coordinate(c, k, a) - node[a]) * grid.cell_size[a]);
    if (std::abs(corner[k]) > lipschitz * std::sqrt(d2)) {
      if (distance) *distance = std::sqrt(d2);
      return k;
    }
  }
  return -1;
}

bool proven_by_a_corner(const Grid_3& grid, const Cube& c, const double* corner, const int* node, double lipschitz) {
  return proving_corner(grid, c, corner, node, lipschitz) >= 0;
}

// True when the corners share a sign and prove every node of the cube not yet exact.
bool settled(const Grid_3& grid, const Cube& c, const double* corner, double lipschitz, const Scratch& s) {
  if (!same_sign(corner)) return false;
  for (int z = c[2]; z <= c[5]; ++z)
    for (int y = c[1]; y <= c[4]; ++y)
      for (int x = c[0]; x <= c[3]; ++x) {
        const int node[3] = {x, y, z};
        if (s.state[lattice_index(x, y, z)] != exact && !proven_by_a_corner(grid, c, corner, node, lipschitz))
          return false;
      }
  return true;
}

// The trilinear interpolation of the cube's corners at a node.
double interpolated(const Cube& c, const double* corner, const int* node) {
  double t[3];
  for (int a = 0; a < 3; ++a) t[a] = c[3 + a] > c[a] ? double(node[a] - c[a]) / (c[3 + a] - c[a]) : 0.0;
  double value = 0;
  for (int k = 0; k < 8; ++k)
    value += corner[k] * (k & 1 ? t[0] : 1 - t[0]) * (k & 2 ? t[1] : 1 - t[1]) * (k & 4 ? t[2] : 1 - t[2]);
  return value;
}

// The cube's unknown nodes get the trilinear interpolation of its corners.
void interpolate(const Cube& c, const double* corner, Scratch& s) {
  for (int z = c[2]; z <= c[5]; ++z)
    for (int y = c[1]; y <= c[4]; ++y)
      for (int x = c[0]; x <= c[3]; ++x) {
        const int q = lattice_index(x, y, z), node[3] = {x, y, z};
        if (s.state[q] == unknown) s.value[q] = interpolated(c, corner, node), s.state[q] = proven;
      }
}

// The cube's unknown nodes that a corner proves get the interpolation of the
// corners, or where the corners differ in sign and it has the other sign,
// the smallest value the proof allows, |f(c)| − L·|n − c| with c's sign; the
// others are requested for exact evaluation.
template <class Request>
void interpolate_proven_nodes(const Grid_3& grid, const Cube& c, const double* corner, double lipschitz, Scratch& s,
                              const Request& request) {
  for (int z = c[2]; z <= c[5]; ++z)
    for (int y = c[1]; y <= c[4]; ++y)
      for (int x = c[0]; x <= c[3]; ++x) {
        const int q = lattice_index(x, y, z), node[3] = {x, y, z};
        if (s.state[q] != unknown) continue;
        double distance = 0;
        const int k = proving_corner(grid, c, corner, node, lipschitz, &distance);
        if (k < 0) {
          request(x, y, z);
          continue;
        }
        double value = interpolated(c, corner, node);
        if ((value < 0) != (corner[k] < 0)) value = std::copysign(std::abs(corner[k]) - lipschitz * distance, corner[k]);
        s.value[q] = value, s.state[q] = proven;
      }
}

// Appends the cube's children: split at the midpoint of every axis longer than one cell.
void split(const Cube& c, std::vector<Cube>& out) {
  int cut[3][3], parts[3];
  for (int a = 0; a < 3; ++a) {
    const int lo = c[a], hi = c[3 + a];
    parts[a] = hi - lo >= 2 ? 2 : 1;
    cut[a][0] = lo, cut[a][1] = parts[a] == 2 ? (lo + hi) / 2 : hi, cut[a][2] = hi;
  }
  for (int pz = 0; pz < parts[2]; ++pz)
    for (int py = 0; py < parts[1]; ++py)
      for (int px = 0; px < parts[0]; ++px)
        out.push_back({cut[0][px], cut[1][py], cut[2][pz], cut[0][px + 1], cut[1][py + 1], cut[2][pz + 1]});
}

// Fills one brick by subdividing it as an octree: a cube's eight corners are
// evaluated exactly; the cube is settled (see settled()) when, with
// |∇f| ≤ L, f has the corners' sign at every node inside. Settled nodes are
// interpolated (same sign); other cubes split in eight until they are
// single cells. So full evaluations gather within a few cells of the zero
// set, with a sparser lattice the farther from it. An interpolated node can
// still face a node of the other sign across an edge (the zero set passes
// between them); evaluate_unsafe_nodes() then evaluates it, so marching
// cubes sees exact values wherever it places a vertex. lipschitz ≤ 0
// evaluates every node.
void fill_brick(Grid_values& values, std::size_t slot, const Cluster_evaluator& evaluate, double lipschitz,
                Shared_nodes& shared, Scratch& s) {
  constexpr int B = Grid_values::brick;
  const Grid_3& grid = values.grid();
  const std::array<int, 3> b = values.brick_coordinates(slot);
  float* v = values.brick_values(slot);
  int first[3], extent[3];
  for (int a = 0; a < 3; ++a) first[a] = b[a] * B, extent[a] = std::min(B, grid.cells[a] - first[a]);
  long neighbour[8];  // slot of brick b + (bit 0, bit 1, bit 2) of the index, or -1
  for (int d = 1; d < 8; ++d) neighbour[d] = values.slot(b[0] + (d & 1), b[1] + (d >> 1 & 1), b[2] + (d >> 2 & 1));
  // The value of a +1 face node from the neighbour that owns it, once published.
  auto published = [&](int x, int y, int z, double& value) {
    const int d = (x == B) | (y == B) << 1 | (z == B) << 2;
    const long owner = neighbour[d];
    if (owner < 0) return false;
    const int local = Grid_values::local_index(x % B, y % B, z % B);
    const std::uint64_t word = shared.exact[std::size_t(owner)][std::size_t(local / 64)].load(std::memory_order_acquire);
    if (!(word >> (local % 64) & 1)) return false;
    value = std::as_const(values).brick_values(std::size_t(owner))[local];
    return true;
  };
  std::array<std::uint64_t, Grid_values::brick_nodes / 64> publishing{};
  auto publish = [&] {  // the bits of the own nodes just stored into v
    for (std::size_t w = 0; w < publishing.size(); ++w)
      if (publishing[w]) shared.exact[slot][w].fetch_or(publishing[w], std::memory_order_release), publishing[w] = 0;
  };
  std::fill(std::begin(s.state), std::end(s.state), char(unknown));
  // Drops the pending nodes whose values arrived since they were requested:
  // own nodes donated, face nodes their owner published meanwhile.
  auto drop_known = [&] {
    shared.collect(slot, s.received);
    for (const auto& [local, value] : s.received)
      if (!s.has_gift[local]) s.gift[local] = value, s.has_gift[local] = true, s.gifted.push_back(local);
    std::size_t kept = 0;
    for (std::size_t m = 0; m < s.pending.size(); ++m) {
      const int q = s.pending[m];
      const auto [x, y, z] = lattice_coordinates(q);
      if (x < B && y < B && z < B) {
        if (s.has_gift[Grid_values::local_index(x, y, z)]) {
          s.value[q] = double(s.gift[Grid_values::local_index(x, y, z)]);
          continue;
        }
      } else if (published(x, y, z, s.value[q])) {
        continue;
      }
      s.xs[kept] = s.xs[m], s.pending[kept] = q, ++kept;
    }
    s.xs.resize(kept), s.pending.resize(kept);
  };
  auto flush = [&] {  // evaluates the pending nodes as one cluster; donates those of unfinished neighbours
    drop_known();
    s.evaluated += s.xs.size();
    s.out.resize(s.xs.size());
    evaluate(s.xs.data(), s.xs.size(), s.out.data());
    for (std::size_t m = 0; m < s.xs.size(); ++m) {
      const int q = s.pending[m];
      const float value = float(s.out[m]);
      s.value[q] = double(value), s.state[q] = exact;
      const auto [x, y, z] = lattice_coordinates(q);
      const int d = (x == B) | (y == B) << 1 | (z == B) << 2;
      if (d == 0) {
        const int local = Grid_values::local_index(x, y, z);
        v[local] = value;
        publishing[std::size_t(local / 64)] |= std::uint64_t(1) << (local % 64);
      } else if (neighbour[d] >= 0) {  // a +1 face node whose owner had not published it
        s.giving[d].emplace_back(std::uint16_t(Grid_values::local_index(x % B, y % B, z % B)), value);
      }
    }
    publish();
    for (int d = 1; d < 8; ++d)
      if (!s.giving[d].empty()) {
        shared.donate(std::size_t(neighbour[d]), s.giving[d]);
        s.giving[d].clear();
      }
    s.xs.clear();
    s.pending.clear();
  };
  auto request = [&](int x, int y, int z) {
    const int q = lattice_index(x, y, z);
    if (s.state[q] == exact) return;
    s.state[q] = exact;  // claimed; the value arrives with flush()
    if ((x == B || y == B || z == B) && published(x, y, z, s.value[q])) return;
    s.xs.push_back(grid.node(first[0] + x, first[1] + y, first[2] + z));
    s.pending.push_back(q);
  };
  if (lipschitz <= 0) {
    for (int z = 0; z <= std::min(extent[2], B - 1); ++z)
      for (int y = 0; y <= std::min(extent[1], B - 1); ++y)
        for (int x = 0; x <= std::min(extent[0], B - 1); ++x) request(x, y, z);
    flush();
  } else {
    s.cubes.assign(1, {0, 0, 0, extent[0], extent[1], extent[2]});
    while (!s.cubes.empty()) {
      for (const Cube& c : s.cubes)
        for (int k = 0; k < 8; ++k)
          request(corner_coordinate(c, k, 0), corner_coordinate(c, k, 1), corner_coordinate(c, k, 2));
      flush();
      s.next.clear();
      for (const Cube& c : s.cubes) {
        if (c[3] - c[0] <= 1 && c[4] - c[1] <= 1 && c[5] - c[2] <= 1) continue;  // a single cell: all exact
        double corner[8];
        for (int k = 0; k < 8; ++k) corner[k] = s.value[corner_index(c, k)];
        if (settled(grid, c, corner, lipschitz, s)) {
          interpolate(c, corner, s);
        } else if (c[3] - c[0] <= 2 && c[4] - c[1] <= 2 && c[5] - c[2] <= 2) {
          // The last split would evaluate every node of the cube; those its
          // corners prove one by one are interpolated instead (hound.off at
          // 200: a quarter fewer evaluations, the same mesh), also where the
          // zero set passes through the cube (another 9%, 13% on a 100k
          // sample of the bunny; the same vertices).
          interpolate_proven_nodes(grid, c, corner, lipschitz, s, request);
        } else {
          split(c, s.next);
        }
      }
      std::swap(s.cubes, s.next);
    }
    flush();  // what the last cubes requested
  }
  // The rest: interpolated nodes, and exact ones that came as gifts.
  std::array<std::uint64_t, Grid_values::brick_nodes / 64> stored;
  for (std::size_t w = 0; w < stored.size(); ++w) stored[w] = shared.exact[slot][w].load(std::memory_order_relaxed);
  for (int z = 0; z <= std::min(extent[2], B - 1); ++z)
    for (int y = 0; y <= std::min(extent[1], B - 1); ++y)
      for (int x = 0; x <= std::min(extent[0], B - 1); ++x) {
        const int q = lattice_index(x, y, z), local = Grid_values::local_index(x, y, z);
        if (s.state[q] == unknown || stored[std::size_t(local / 64)] >> (local % 64) & 1) continue;
        v[local] = float(s.value[q]);
        if (s.state[q] == exact) publishing[std::size_t(local / 64)] |= std::uint64_t(1) << (local % 64);
      }
  publish();
  for (std::uint16_t local : s.gifted) s.has_gift[local] = false;
  s.gifted.clear();
  shared.finished[slot].store(true, std::memory_order_release);
}

// The own nodes of brick `slot` that were interpolated although an axis
// neighbour has the other sign: the zero set passes between them (a proof
// covers its node's sign only), or the Lipschitz bound did not hold there.
void find_unsafe_nodes(const Grid_values& values, std::size_t slot, const Shared_nodes& shared,
                       std::vector<int>& unsafe) {
  constexpr int B = Grid_values::brick;
  unsafe.clear();
  const std::array<int, 3> b = values.brick_coordinates(slot);
  const float* v = values.brick_values(slot);
  const auto& exact_nodes = shared.exact[slot];
  long face[3][2];  // slot of the brick across each face (axis, side), or -1
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) {
      int c[3] = {b[0], b[1], b[2]};
      c[a] += side ? 1 : -1;
      face[a][side] = values.slot(c[0], c[1], c[2]);
    }
  for (int z = 0; z < B; ++z)
    for (int y = 0; y < B; ++y)
      for (int x = 0; x < B; ++x) {
        const int local = Grid_values::local_index(x, y, z);
        if (exact_nodes[std::size_t(local / 64)].load(std::memory_order_relaxed) >> (local % 64) & 1 ||
            std::isnan(v[local]))
          continue;
        const bool negative = v[local] < 0;
        bool unsafe_here = false;
        for (int a = 0; a < 3 && !unsafe_here; ++a)
          for (int side = 0; side < 2 && !unsafe_here; ++side) {
            int c[3] = {x, y, z};
            c[a] += side ? 1 : -1;
            const float* w = v;
            if (c[a] < 0 || c[a] >= B) {
              if (face[a][side] < 0) continue;
              w = values.brick_values(std::size_t(face[a][side]));
              c[a] = side ? 0 : B - 1;
            }
            const float neighbour = w[Grid_values::local_index(c[0], c[1], c[2])];
            unsafe_here = !std::isnan(neighbour) && (neighbour < 0) != negative;
          }
        if (unsafe_here) unsafe.push_back(local);
      }
}

// Band_sharing: the part each of `slots` belongs to, runs of equal brick
// counts in the Morton order of the bricks, so that a part is a compact
// region of the band rather than a slab.
std::uint64_t morton_key(const std::array<int, 3>& b) {
  std::uint64_t key = 0;
  for (int bit = 0; bit < 21; ++bit)
    for (int a = 0; a < 3; ++a) key |= std::uint64_t(b[a] >> bit & 1) << (3 * bit + a);
  return key;
}

std::vector<int> band_parts(const Grid_values& values, const std::vector<std::size_t>& slots, int parts) {
  std::vector<std::uint64_t> keys(slots.size());
  for (std::size_t q = 0; q < slots.size(); ++q) keys[q] = morton_key(values.brick_coordinates(slots[q]));
  std::vector<std::size_t> order(slots.size());
  for (std::size_t q = 0; q < order.size(); ++q) order[q] = q;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return keys[a] < keys[b]; });
  std::vector<int> part_of(slots.size());
  for (std::size_t r = 0; r < order.size(); ++r) part_of[order[r]] = int(r * std::size_t(parts) / order.size());
  return part_of;
}

bool own(const Band_sharing& sharing, const std::vector<int>& part_of, std::size_t q) {
  return !sharing.shared() || part_of[q] == sharing.part;
}

template <class T>
void append_bytes(std::vector<char>& bytes, const T* data, std::size_t count) {
  const char* from = reinterpret_cast<const char*>(data);
  bytes.insert(bytes.end(), from, from + count * sizeof(T));
}

// Reads the parts' bytes in part order, each part's in the order it wrote them.
class Part_reader {
 public:
  explicit Part_reader(const std::vector<char>& bytes) : bytes_(bytes) {}
  template <class T>
  void read(T* into, std::size_t count) {
    const std::size_t size = count * sizeof(T);
    if (at_ + size > bytes_.size()) throw Error("the band's exchange returned fewer bytes than the parts wrote");
    std::memcpy(into, bytes_.data() + at_, size);
    at_ += size;
  }
  void skip(std::size_t size) { at_ += size; }
  bool done() const { return at_ == bytes_.size(); }

 private:
  const std::vector<char>& bytes_;
  std::size_t at_ = 0;
};

// After the fill: each part's bricks, values and exact bits, to every part,
// in rounds of at most `round_bricks` bricks a part, so the exchange's
// buffers stay small beside the band (the 1M-point sample at 512, two
// parts: 107 MiB more on the peak when the whole band went at once).
// Returns the evaluations of all parts.
std::size_t exchange_filled_bricks(Grid_values& values, const std::vector<std::size_t>& slots, Shared_nodes& shared,
                                   const Band_sharing& sharing, const std::vector<int>& part_of,
                                   std::size_t evaluated) {
  constexpr std::size_t words = Grid_values::brick_nodes / 64, round_bricks = 1024;
  std::vector<std::vector<std::size_t>> bricks_of(std::size_t(sharing.parts));  // indices into slots, ascending
  for (std::size_t q = 0; q < slots.size(); ++q) bricks_of[std::size_t(part_of[q])].push_back(q);
  std::size_t most = 0;
  for (const auto& b : bricks_of) most = std::max(most, b.size());
  const std::size_t rounds = std::max<std::size_t>(1, (most + round_bricks - 1) / round_bricks);
  const std::vector<std::size_t>& mine = bricks_of[std::size_t(sharing.part)];
  std::size_t total = 0;
  std::vector<char> bytes;
  for (std::size_t round = 0; round < rounds; ++round) {
    const std::size_t first = round * round_bricks;
    bytes.clear();
    if (round == 0) {  // the counts first
      const std::uint64_t count = evaluated;
      append_bytes(bytes, &count, 1);
    }
    for (std::size_t r = first; r < std::min(mine.size(), first + round_bricks); ++r) {
      const std::size_t slot = slots[mine[r]];
      std::uint64_t exact[words];
      for (std::size_t w = 0; w < words; ++w) exact[w] = shared.exact[slot][w].load(std::memory_order_relaxed);
      append_bytes(bytes, std::as_const(values).brick_values(slot), Grid_values::brick_nodes);
      append_bytes(bytes, exact, words);
    }
    const std::vector<char> all = sharing.all_gather(bytes);
    Part_reader reader(all);
    for (int part = 0; part < sharing.parts; ++part) {
      if (round == 0) {
        std::uint64_t count = 0;
        reader.read(&count, 1);
        total += std::size_t(count);
      }
      const std::vector<std::size_t>& theirs = bricks_of[std::size_t(part)];
      for (std::size_t r = first; r < std::min(theirs.size(), first + round_bricks); ++r) {
        if (part == sharing.part) {
          reader.skip(Grid_values::brick_nodes * sizeof(float) + words * sizeof(std::uint64_t));
          continue;
        }
        const std::size_t slot = slots[theirs[r]];
        std::uint64_t exact[words];
        reader.read(values.brick_values(slot), Grid_values::brick_nodes);
        reader.read(exact, words);
        for (std::size_t w = 0; w < words; ++w) shared.exact[slot][w].store(exact[w], std::memory_order_relaxed);
      }
    }
    if (!reader.done()) throw Error("the band's exchange returned more bytes than the parts wrote");
  }
  return total;
}

// After a round of the unsafe nodes: the values each part evaluated, in the
// order every part found them (the same everywhere), to every part.
void exchange_unsafe_nodes(Grid_values& values, const std::vector<std::size_t>& slots,
                           const std::vector<std::vector<int>>& unsafe, Shared_nodes& shared,
                           const Band_sharing& sharing, const std::vector<int>& part_of) {
  std::vector<char> bytes;
  for (std::size_t q = 0; q < slots.size(); ++q) {
    if (part_of[q] != sharing.part) continue;
    const float* v = std::as_const(values).brick_values(slots[q]);
    for (int local : unsafe[q]) append_bytes(bytes, v + local, 1);
  }
  const std::vector<char> all = sharing.all_gather(bytes);
  Part_reader reader(all);
  for (int part = 0; part < sharing.parts; ++part)
    for (std::size_t q = 0; q < slots.size(); ++q) {
      if (part_of[q] != part) continue;
      if (part == sharing.part) {
        reader.skip(unsafe[q].size() * sizeof(float));
        continue;
      }
      float* v = values.brick_values(slots[q]);
      for (int local : unsafe[q]) {
        reader.read(v + local, 1);
        shared.exact[slots[q]][std::size_t(local / 64)].fetch_or(std::uint64_t(1) << (local % 64),
                                                                  std::memory_order_relaxed);
      }
    }
  if (!reader.done()) throw Error("the band's exchange returned more bytes than the parts wrote");
}

// Evaluates the unsafe nodes exactly, in rounds until none is left (a node
// whose exact sign differs can make its neighbours unsafe in turn): marching
// cubes then sees exact values at both ends of every edge it cuts, whatever
// |∇f| did. Two phases per round, find then evaluate, so no brick reads a
// value another is rewriting and the result does not depend on the threads.
std::size_t evaluate_unsafe_nodes(Grid_values& values, const std::vector<std::size_t>& slots,
                                  Shared_nodes& shared, const Cluster_evaluator& evaluate, int threads,
                                  const Band_sharing& sharing, const std::vector<int>& part_of) {
  constexpr int B = Grid_values::brick;
  const std::ptrdiff_t n = std::ptrdiff_t(slots.size());
  std::vector<std::vector<int>> unsafe(slots.size());
  // After the first round only bricks that changed, or beside one that did
  // (across a face), can have new unsafe nodes: the later rounds (hound.off
  // at 200: five, the last three finding 56, 4 and 0 nodes) scan those alone.
  std::vector<char> changed(values.brick_count(), 1);
  auto near_a_change = [&](std::size_t slot) {
    if (changed[slot]) return true;
    const std::array<int, 3> b = values.brick_coordinates(slot);
    for (int a = 0; a < 3; ++a)
      for (int side = -1; side <= 1; side += 2) {
        int c[3] = {b[0], b[1], b[2]};
        c[a] += side;
        const long neighbour = values.slot(c[0], c[1], c[2]);
        if (neighbour >= 0 && changed[std::size_t(neighbour)]) return true;
      }
    return false;
  };
  std::size_t evaluated = 0;
  while (true) {  // ends: every round makes at least one more node exact
    std::size_t found = 0;
#pragma omp parallel for schedule(dynamic, 16) num_threads(team_size(threads)) reduction(+ : found)
    for (std::ptrdiff_t q = 0; q < n; ++q) {
      const std::size_t slot = slots[std::size_t(q)];
      unsafe[std::size_t(q)].clear();
      if (near_a_change(slot)) find_unsafe_nodes(values, slot, shared, unsafe[std::size_t(q)]);
      found += unsafe[std::size_t(q)].size();
    }
    if (found == 0) break;
    std::fill(changed.begin(), changed.end(), 0);
    for (std::ptrdiff_t q = 0; q < n; ++q) changed[slots[std::size_t(q)]] = !unsafe[std::size_t(q)].empty();
    evaluated += found;
#pragma omp parallel num_threads(team_size(threads))
    {
      std::vector<Point> xs;
      std::vector<double> out;
#pragma omp for schedule(dynamic, 16)
      for (std::ptrdiff_t q = 0; q < n; ++q) {
        const std::vector<int>& nodes = unsafe[std::size_t(q)];
        if (nodes.empty() || !own(sharing, part_of, std::size_t(q))) continue;
        const std::size_t slot = slots[std::size_t(q)];
        const std::array<int, 3> b = values.brick_coordinates(slot);
        xs.clear();
        for (int local : nodes)
          xs.push_back(values.grid().node(b[0] * B + local % B, b[1] * B + local / B % B, b[2] * B + local / (B * B)));
        out.resize(xs.size());
        evaluate(xs.data(), xs.size(), out.data());
        float* v = values.brick_values(slot);
        for (std::size_t m = 0; m < nodes.size(); ++m) {
          v[nodes[m]] = float(out[m]);
          shared.exact[slot][std::size_t(nodes[m] / 64)].fetch_or(std::uint64_t(1) << (nodes[m] % 64),
                                                                     std::memory_order_relaxed);
        }
      }
    }
    if (sharing.shared()) exchange_unsafe_nodes(values, slots, unsafe, shared, sharing, part_of);
  }
  return evaluated;
}

// The allocated bricks of `keys` (all when empty), in the order they are
// filled: +1 neighbours first (see Shared_nodes).
std::vector<std::size_t> fill_order(const Grid_values& values, const std::vector<std::uint64_t>& keys) {
  std::vector<std::size_t> slots;
  if (keys.empty()) {
    for (std::size_t s = 0; s < values.brick_count(); ++s) slots.push_back(s);
  } else {
    for (std::uint64_t key : keys) {
      const auto b = Grid_values::decode(key);
      const long s = values.slot(b[0], b[1], b[2]);
      if (s >= 0) slots.push_back(std::size_t(s));
    }
  }
  std::reverse(slots.begin(), slots.end());
  return slots;
}

}  // namespace

std::vector<std::size_t> part_slots(const Grid_values& values, const std::vector<std::uint64_t>& keys,
                                    const Band_sharing& sharing) {
  const std::vector<std::size_t> slots = fill_order(values, keys);
  if (!sharing.shared()) return slots;
  const std::vector<int> part_of = band_parts(values, slots, sharing.parts);
  std::vector<std::size_t> mine;
  for (std::size_t q = 0; q < slots.size(); ++q)
    if (own(sharing, part_of, q)) mine.push_back(slots[q]);
  return mine;
}

std::size_t evaluate_bricks(Grid_values& values, const std::vector<std::uint64_t>& keys, const Cluster_evaluator& evaluate,
                     double lipschitz, int threads, const std::function<bool(std::size_t, std::size_t)>& progress,
                     const Band_sharing& sharing, const Brick_tiles& tiles) {
  sharing.validate();
  if (sharing.tiles > 1 && !tiles.make) throw Error("a band filled in tiles needs each tile's evaluator");
  const std::vector<std::size_t> slots = fill_order(values, keys);
  for (std::size_t s : slots) values.make_writable(s);  // a uniform brick asked for is filled like any other
  const std::vector<int> part_of = sharing.shared() ? band_parts(values, slots, sharing.parts) : std::vector<int>();
  std::vector<std::size_t> filled;  // the indices into slots of this part's bricks, in their order
  for (std::size_t q = 0; q < slots.size(); ++q)
    if (own(sharing, part_of, q)) filled.push_back(q);
  // The tiles: runs of equal brick counts in Morton order, each in fill order.
  std::vector<std::vector<std::size_t>> tile_bricks(1);  // indices into slots
  if (sharing.tiles > 1) {
    std::vector<std::size_t> mine;
    for (std::size_t q : filled) mine.push_back(slots[q]);
    const std::vector<int> tile_of = band_parts(values, mine, sharing.tiles);
    tile_bricks.assign(std::size_t(sharing.tiles), {});
    for (std::size_t r = 0; r < filled.size(); ++r) tile_bricks[std::size_t(tile_of[r])].push_back(filled[r]);
  } else {
    tile_bricks[0] = filled;
  }
  Shared_nodes shared(values.brick_count());
  std::atomic<std::size_t> done{0};
  std::atomic<bool> cancelled{false};
  std::atomic<std::size_t> evaluated{0};
  for (const std::vector<std::size_t>& tile : tile_bricks) {
    if (tile.empty()) continue;
    Cluster_evaluator own_evaluator;
    if (sharing.tiles > 1) {
      std::vector<std::size_t> tile_slots;
      for (std::size_t q : tile) tile_slots.push_back(slots[q]);
      own_evaluator = tiles.make(tile_slots);
    }
    const Cluster_evaluator& tile_evaluate = sharing.tiles > 1 ? own_evaluator : evaluate;
    const std::ptrdiff_t n = std::ptrdiff_t(tile.size());
#pragma omp parallel num_threads(team_size(threads))
    {
      Scratch scratch;
#pragma omp for schedule(dynamic, 4)
      for (std::ptrdiff_t q = 0; q < n; ++q) {
        if (cancelled.load(std::memory_order_relaxed)) continue;
        const std::size_t s = slots[tile[std::size_t(q)]];
        fill_brick(values, s, tile_evaluate, lipschitz, shared, scratch);
        const std::size_t bricks_done = ++done;
#ifdef _OPENMP
        const bool reporter = omp_get_thread_num() == 0;
#else
        const bool reporter = true;
#endif
        if (progress && reporter && !progress(bricks_done, filled.size())) cancelled = true;
      }
      evaluated += scratch.evaluated;
    }
    if (cancelled) throw Cancelled();
  }
  std::size_t total = evaluated;
  if (sharing.shared()) total = exchange_filled_bricks(values, slots, shared, sharing, part_of, total);
  if (lipschitz > 0) total += evaluate_unsafe_nodes(values, slots, shared, evaluate, threads, sharing, part_of);
  return total;
}

}  // namespace mlsurf
