// mlsurf: sparse, brick-structured storage of values on the nodes of a Grid_3.
#pragma once
#include <mlsurf/band_sharing.h>
#include <mlsurf/grid.h>

#include <cassert>
#include <cstdint>
#include <functional>
#include <vector>

namespace mlsurf {

/// \brief Node values stored in bricks of 8×8×8 nodes; only allocated
/// bricks hold values, so memory follows the band around the surface,
/// never the R³ volume (a 1024³ grid is 2³⁰ nodes; its band a few percent).
///
/// Brick (bi,bj,bk) owns nodes [8b, 8b + 8) along each axis. Bricks are kept
/// in increasing key order, so every loop over them is deterministic.
class Grid_values {
 public:
  static constexpr int brick = 8;
  static constexpr int brick_nodes = brick * brick * brick;

  explicit Grid_values(const Grid_3& grid) : grid_(grid) {}

  const Grid_3& grid() const { return grid_; }
  std::array<int, 3> brick_counts() const {
    return {(grid_.cells[0] + brick) / brick, (grid_.cells[1] + brick) / brick, (grid_.cells[2] + brick) / brick};
  }

  /// \brief Allocates the given bricks (keys from brick_key(), any order,
  /// duplicates allowed), replacing the current set. Values start at NaN.
  void allocate(std::vector<std::uint64_t> keys);
  /// \brief The same for `keys`, and beside them `uniform` bricks (keys not
  /// among `keys`), each one value at all its nodes: such a brick stores no
  /// values of its own (the band's shell, half the bricks, holds a sign
  /// only) until set() or raise_boundary() changes one of its nodes.
  void allocate(std::vector<std::uint64_t> keys, const std::vector<std::pair<std::uint64_t, float>>& uniform);
  /// Allocates every brick: the dense reference mode.
  void allocate_all();

  std::size_t brick_count() const { return keys_.size(); }
  std::size_t node_count() const { return keys_.size() * brick_nodes; }
  std::size_t memory_bytes() const { return memory_bytes(keys_.size() - uniform_count_, uniform_count_); }
  /// What `bricks` allocated bricks and `uniform` uniform ones take: values,
  /// key, hash and storage entries.
  static std::size_t memory_bytes(std::size_t bricks, std::size_t uniform = 0) {
    return bricks * (brick_nodes * sizeof(float) + per_brick) + uniform * per_brick;
  }
  std::uint64_t key(std::size_t slot) const { return keys_[slot]; }
  std::array<int, 3> brick_coordinates(std::size_t slot) const { return decode(keys_[slot]); }
  bool is_uniform(std::size_t slot) const { return storage_[slot] & uniform_bit; }
  /// The brick's values, writable: not a uniform brick's (make_writable()
  /// first; the const overload reads any brick).
  float* brick_values(std::size_t slot) {
    assert(!is_uniform(slot));
    return values_.data() + std::size_t(storage_[slot]) * brick_nodes;
  }
  const float* brick_values(std::size_t slot) const {
    const std::uint32_t at = storage_[slot];
    return at & uniform_bit ? constants_.data() + std::size_t(at & ~uniform_bit) * brick_nodes
                            : values_.data() + std::size_t(at) * brick_nodes;
  }
  /// Gives a uniform brick values of its own, equal to its one value; moves
  /// the storage, so no other brick_values() pointer survives it, and it is
  /// not for concurrent use.
  void make_writable(std::size_t slot);
  /// Slot of brick (bi,bj,bk), or -1 when it is not allocated.
  long slot(int bi, int bj, int bk) const;

  /// Value at node (i,j,k); false where the node lies outside allocated bricks.
  bool value(int i, int j, int k, float& v) const;
  void set(int i, int j, int k, float v);  ///< the node's brick must be allocated
  /// Makes the nodes on the grid's outer faces positive, so the mesh never
  /// runs into the grid's boundary: a negative node there (a hole's closure
  /// reaching past the box) becomes −value, so the box cuts the closure flat,
  /// midway to the next node; a positive one keeps its value (the box may lie
  /// within a cell or two of a closed surface, make_grid's `reach`); a NaN,
  /// a node never evaluated, becomes `v`.
  void raise_boundary(float v);

  static std::uint64_t brick_key(int bi, int bj, int bk) {
    return (std::uint64_t(bi) << 42) | (std::uint64_t(bj) << 21) | std::uint64_t(bk);
  }
  static std::array<int, 3> decode(std::uint64_t key) {
    return {int(key >> 42), int((key >> 21) & 0x1fffff), int(key & 0x1fffff)};
  }
  static int local_index(int li, int lj, int lk) { return (lk * brick + lj) * brick + li; }

 private:
  // The slot of a key: open addressing with linear probing in a table of
  // twice the bricks or more (a power of two). std::unordered_map's nodes
  // cost a cache miss per lookup, and marching cubes, the normals and the
  // fill look up a brick for every node they read across a brick face.
  static constexpr std::uint64_t no_key = ~std::uint64_t(0);
  std::size_t home(std::uint64_t key) const { return std::size_t((key * 0x9E3779B97F4A7C15ull) >> hash_shift_); }

  static constexpr std::size_t per_brick = 36;  // key, hash entry (key and slot) and storage entry
  static constexpr std::uint32_t uniform_bit = 0x80000000u;

  Grid_3 grid_;
  std::vector<std::uint64_t> keys_;
  // Per slot: its brick's index in values_, or uniform_bit and the index of
  // its value's brick in constants_ (one brick per distinct uniform value).
  std::vector<std::uint32_t> storage_;
  std::vector<float> constants_;
  std::size_t uniform_count_ = 0;
  std::vector<std::uint64_t> table_keys_;
  std::vector<std::uint32_t> table_slots_;
  int hash_shift_ = 64;
  std::vector<float> values_;
};

/// Evaluates a cluster of nearby points: fills values[0..n).
using Cluster_evaluator = std::function<void(const Point* xs, std::size_t n, double* values)>;

/// The evaluator of the bricks of one tile (Band_sharing::tiles), by their
/// slots: made when the tile is filled, dropped after it.
struct Brick_tiles {
  std::function<Cluster_evaluator(const std::vector<std::size_t>& slots)> make;
};

/// The slots of the bricks evaluate_bricks() fills in this process with
/// `sharing`: every allocated brick of `keys` (all when empty) alone, else
/// this part's.
std::vector<std::size_t> part_slots(const Grid_values& values, const std::vector<std::uint64_t>& keys,
                                    const Band_sharing& sharing);

/// \brief Fills the allocated bricks `keys` (all when empty), calling
/// `evaluate` on clusters of each brick's nodes, in parallel over bricks with
/// OpenMP (`threads` = 0: all cores). The result does not depend on the
/// thread count.
///
/// With `lipschitz` > 0 (a bound on |∇f|), each brick is refined as an
/// octree: a cube's corners are evaluated, and the nodes inside are
/// interpolated when the corners share a sign and each node is proven by one
/// of them, |f(c)| > lipschitz·|n − c|; other cubes split, and in the last
/// split (cubes two cells wide) only the nodes no corner proves are
/// evaluated. The full evaluation then runs only within a few cells of the
/// zero set, on ever sparser lattices farther out, so the cost follows the
/// surface rather than the band's volume. A proven node can lie beside one
/// of the other sign (the zero set passes between them), and where f is
/// steeper than the bound it can have the wrong sign; a last pass finds
/// every interpolated node with an axis neighbour of the other sign and
/// evaluates it, until none is left, so every grid edge with a sign change
/// has exact values at both ends whatever |∇f| is. (What the bound can still
/// miss is a pocket of the other sign no exact node touches.) 0 evaluates
/// every node.
/// `evaluate` must give a point the same value in any cluster: bricks read
/// the values of their +1 faces from neighbours that evaluated them, and
/// every value is rounded to float as soon as it is computed, so the result
/// does not depend on the thread count. `progress(done, total)` is called
/// from the calling thread now and then; returning false cancels.
/// \returns the number of full evaluations of f (it can vary by a few
///   between runs: a face node is evaluated twice when its two bricks run at
///   the same time).
/// With `sharing` across processes (Band_sharing), this process fills the
/// bricks of its part and receives the others': the result is the same in
/// every process, and the same as one process's; the count returned is all
/// parts'. Every part must call it with the same arguments but `sharing.part`.
/// With `tiles` (Band_sharing::tiles > 1), this process's bricks are filled
/// in tiles one after another, each by the evaluator tiles.make() returns
/// for its bricks, dropped when they are filled; `evaluate` then serves the
/// last pass alone. Every evaluator must give a node the same value.
/// \throws Cancelled when the progress callback asked to stop.
std::size_t evaluate_bricks(Grid_values& values, const std::vector<std::uint64_t>& keys,
                     const Cluster_evaluator& evaluate, double lipschitz = 0, int threads = 0,
                     const std::function<bool(std::size_t, std::size_t)>& progress = {},
                     const Band_sharing& sharing = {}, const Brick_tiles& tiles = {});

}  // namespace mlsurf
