// Removing far-field zero crossings beyond every site's support.
#include <mlsurf/internal/far_field_pockets.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <unordered_set>
#include <utility>

#include <mlsurf/internal/threads.h>

namespace mlsurf {

namespace {

using Node = std::array<int, 3>;

std::uint64_t node_key(const Grid_3& grid, const Node& n) {
  return (std::uint64_t(n[2]) * std::uint64_t(grid.cells[1] + 1) + std::uint64_t(n[1])) *
             std::uint64_t(grid.cells[0] + 1) + std::uint64_t(n[0]);
}

// f → −f; a node at exactly 0 (outside) moves just inside.
float turned(float v) { return v == 0 ? -std::numeric_limits<float>::min() : -v; }

// A bit per allocated node of the grid (brick slot × 512 + local index).
class Node_bits {
 public:
  explicit Node_bits(std::size_t nodes) : words_((nodes + 63) / 64, 0) {}
  bool test(std::size_t i) const { return words_[i / 64] >> (i % 64) & 1; }
  void set(std::size_t i) { words_[i / 64] |= std::uint64_t(1) << (i % 64); }
  void reset(std::size_t i) { words_[i / 64] &= ~(std::uint64_t(1) << (i % 64)); }

 private:
  std::vector<std::uint64_t> words_;
};

// Whether a node may join a pocket: beyond the support, and not in one of
// the kept bricks (sorted keys).
class Pocket_ground {
 public:
  Pocket_ground(const Grid_3& grid, const std::function<bool(const Point&)>& beyond_support,
                const std::vector<std::uint64_t>& kept_bricks)
      : grid_(grid), beyond_support_(beyond_support), kept_(kept_bricks) {}
  bool operator()(const Node& n) const {
    constexpr int B = Grid_values::brick;
    const std::uint64_t brick = Grid_values::brick_key(n[0] / B, n[1] / B, n[2] / B);
    if (!kept_.empty() && std::binary_search(kept_.begin(), kept_.end(), brick)) return false;
    return beyond_support_(grid_.node(n[0], n[1], n[2]));
  }

 private:
  const Grid_3& grid_;
  const std::function<bool(const Point&)>& beyond_support_;
  const std::vector<std::uint64_t>& kept_;
};

class Pocket_finder {
 public:
  // Its state is a few bits per allocated node (half a byte: an eighth of
  // the values), not hash sets: the sides of a hole's closure grow to the
  // cap, 65536 nodes each, and std::unordered_set made that 0.1 s a side.
  Pocket_finder(Grid_values& values, const Pocket_ground& ground)
      : values_(values),
        grid_(values.grid()),
        ground_(ground),
        beyond_known_(values.node_count()),
        beyond_(values.node_count()),
        large_(values.node_count()),
        seen_(values.node_count()) {}

  // The node's index among the allocated ones, or −1 outside them.
  long index(const Node& n) const {
    constexpr int B = Grid_values::brick;
    const long slot = values_.slot(n[0] / B, n[1] / B, n[2] / B);
    return slot < 0 ? -1 : slot * Grid_values::brick_nodes + Grid_values::local_index(n[0] % B, n[1] % B, n[2] % B);
  }
  float value(long i) const {
    return std::as_const(values_).brick_values(std::size_t(i) / Grid_values::brick_nodes)[i % Grid_values::brick_nodes];
  }

  bool beyond(long i, const Node& n) {
    if (!beyond_known_.test(std::size_t(i))) {
      beyond_known_.set(std::size_t(i));
      if (ground_(n)) beyond_.set(std::size_t(i));
    }
    return beyond_.test(std::size_t(i));
  }

  // Grows the same-signed nodes beyond the support around `a` and `b` in step;
  // returns the side that closed first, or nothing when both outgrew `cap`.
  // A side that outgrew the cap is remembered as large, and so is one that
  // reaches a node of a large side (it is part of that side): the many edges
  // of one large sign change do not each grow it again (a hole's flat cap
  // of far field, 5k such edges: 2.1 s before the second rule, 0.55 s after).
  std::vector<Node> smaller_side(const Node& a, const Node& b, std::size_t cap) {
    const long ia = index(a), ib = index(b);
    bool large[2] = {large_.test(std::size_t(ia)), large_.test(std::size_t(ib))};
    if (large[0] && large[1]) return {};
    Side side[2];
    side[0].start(a, ia, *this), side[1].start(b, ib, *this);
    std::vector<Node> pocket;
    while (pocket.empty() && !(large[0] && large[1])) {
      for (int q = 0; q < 2; ++q) {
        if (large[q]) continue;
        Side& s = side[q];
        if (s.frontier.empty()) {
          pocket = std::move(s.members);
          break;
        }
        s.grow(*this);
        if (s.joins_large || s.members.size() > cap) {
          large[q] = true;
          for (const Node& n : s.members) large_.set(std::size_t(index(n)));
        }
      }
    }
    for (long i : touched_) seen_.reset(std::size_t(i));  // a side sees only its own sign: one set for both
    touched_.clear();
    return pocket;
  }

  void turn(const std::vector<Node>& pocket) {
    for (const Node& n : pocket) values_.set(n[0], n[1], n[2], turned(value(index(n))));
  }

 private:
  struct Side {
    bool negative = false;
    bool joins_large = false;  // a member is a member of a large side
    std::deque<Node> frontier;
    std::vector<Node> members;

    void start(const Node& n, long i, Pocket_finder& f) {
      negative = f.value(i) < 0;
      frontier.assign(1, n);
      members.assign(1, n);
      f.see(i);
    }
    void grow(Pocket_finder& f) {
      const Node n = frontier.front();
      frontier.pop_front();
      for (int a = 0; a < 3; ++a)
        for (int step = -1; step <= 1; step += 2) {
          Node m = n;
          m[a] += step;
          if (m[a] < 0 || m[a] > f.grid_.cells[a]) continue;
          const long i = f.index(m);
          if (i < 0) continue;
          const float v = f.value(i);
          if (std::isnan(v) || (v < 0) != negative || f.seen_.test(std::size_t(i))) continue;
          f.see(i);
          if (!f.beyond(i, m)) continue;
          joins_large = joins_large || f.large_.test(std::size_t(i));
          frontier.push_back(m);
          members.push_back(m);
        }
    }
  };
  void see(long i) { seen_.set(std::size_t(i)), touched_.push_back(i); }

  Grid_values& values_;
  const Grid_3& grid_;
  const Pocket_ground& ground_;
  Node_bits beyond_known_, beyond_;  // ground_, asked once a node
  Node_bits large_;                  // members of sides larger than the cap
  Node_bits seen_;                   // of the sides growing now, cleared through touched_
  std::vector<long> touched_;
};

// Where a turned pocket meets same-signed nodes within the support, its
// border is now a sign change whose ends may be interpolated values (the
// octree's), which would place the mesh's vertices there by interpolation:
// both ends are evaluated, the pocket's end negated, so the mesh is the one
// an all-exact grid gives.
void evaluate_pocket_borders(Grid_values& values, const std::vector<Node>& pockets, const Cluster_evaluator& evaluate) {
  const Grid_3& grid = values.grid();
  std::unordered_set<std::uint64_t> pocket_keys, queued;
  auto key = [&](const Node& n) { return node_key(grid, n); };
  for (const Node& n : pockets) pocket_keys.insert(key(n));
  std::vector<Node> ends;
  for (const Node& n : pockets) {
    float v;
    values.value(n[0], n[1], n[2], v);
    for (int a = 0; a < 3; ++a)
      for (int step = -1; step <= 1; step += 2) {
        Node m = n;
        m[a] += step;
        float w;
        if (m[a] < 0 || m[a] > grid.cells[a] || !values.value(m[0], m[1], m[2], w) || std::isnan(w) ||
            (w < 0) == (v < 0))
          continue;
        for (const Node& e : {n, m})
          if (queued.insert(key(e)).second) ends.push_back(e);
      }
  }
  std::vector<Point> xs;
  for (const Node& e : ends) xs.push_back(grid.node(e[0], e[1], e[2]));
  std::vector<double> exact(xs.size());
  if (!xs.empty()) evaluate(xs.data(), xs.size(), exact.data());
  for (std::size_t q = 0; q < ends.size(); ++q) {
    const Node& e = ends[q];
    const float f = float(exact[q]);
    values.set(e[0], e[1], e[2], pocket_keys.count(key(e)) ? turned(f) : f);
  }
}

}  // namespace

Far_field_pockets remove_far_field_pockets(Grid_values& values,
                                           const std::function<bool(const Point&)>& beyond_support,
                                           std::size_t max_pocket_nodes, int threads,
                                           const Cluster_evaluator& evaluate,
                                           const std::vector<std::uint64_t>& kept_bricks) {
  constexpr int B = Grid_values::brick;
  const Grid_3& grid = values.grid();
  const Pocket_ground ground(grid, beyond_support, kept_bricks);
  // First, in parallel, every edge from a brick's own node along +axis whose
  // signs differ and whose nodes are both beyond the support.
  std::vector<std::vector<std::array<Node, 2>>> crossings(values.brick_count());
  const std::ptrdiff_t bricks = std::ptrdiff_t(values.brick_count());
#pragma omp parallel for schedule(dynamic, 16) num_threads(team_size(threads))
  for (std::ptrdiff_t q = 0; q < bricks; ++q) {
    const std::size_t s = std::size_t(q);
    const auto b = values.brick_coordinates(s);
    const float* own = std::as_const(values).brick_values(s);  // read only: uniform bricks too
    for (int z = 0; z < B; ++z)
      for (int y = 0; y < B; ++y)
        for (int x = 0; x < B; ++x) {
          const float v = own[Grid_values::local_index(x, y, z)];
          if (std::isnan(v)) continue;
          const Node n = {b[0] * B + x, b[1] * B + y, b[2] * B + z};
          for (int a = 0; a < 3; ++a) {
            Node m = n;
            if (++m[a] > grid.cells[a]) continue;
            const int local[3] = {x + (a == 0), y + (a == 1), z + (a == 2)};
            float w;
            if (local[a] < B) w = own[Grid_values::local_index(local[0], local[1], local[2])];
            else if (!values.value(m[0], m[1], m[2], w)) continue;
            if (std::isnan(w) || (v < 0) == (w < 0)) continue;
            if (ground(n) && ground(m)) crossings[s].push_back({n, m});
          }
        }
  }
  // Then, serially in brick order, the pockets.
  if (std::all_of(crossings.begin(), crossings.end(), [](const auto& list) { return list.empty(); })) return {};
  Far_field_pockets report;
  Pocket_finder finder(values, ground);
  std::vector<Node> pocket_nodes;  // of every turned pocket
  for (const auto& list : crossings)
    for (const auto& [n, m] : list) {
      const float v = finder.value(finder.index(n)), w = finder.value(finder.index(m));
      if ((v < 0) == (w < 0)) continue;  // an earlier pocket took it
      const std::vector<Node> pocket = finder.smaller_side(n, m, max_pocket_nodes);
      if (pocket.empty()) {
        ++report.unresolved;
        continue;
      }
      finder.turn(pocket);
      ++report.pockets;
      report.nodes += pocket.size();
      if (evaluate) pocket_nodes.insert(pocket_nodes.end(), pocket.begin(), pocket.end());
    }
  if (evaluate) evaluate_pocket_borders(values, pocket_nodes, evaluate);
  return report;
}

}  // namespace mlsurf
