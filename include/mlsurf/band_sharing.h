// mlsurf: the band's evaluation shared between processes (mlsurf-mpi's
// ranks) and split into tiles within one.
#pragma once
#include <cstddef>
#include <functional>
#include <vector>

namespace mlsurf {

/// \brief Splits a reconstruction between `parts` processes that each run
/// it on the same input, so that each ends with the same mesh as one process
/// alone, vertex for vertex.
///
/// - The searches per point (the offsets' ε, the spacing's neighbour
///   distances) are split into equal shares of the points and exchanged.
/// - The band's bricks are split into runs of equal brick counts in Morton
///   order. Each part indexes the sites near its own run
///   (Mls_implicit_function_3::sites_near()), fills its bricks, and the
///   bricks are exchanged. The last pass, which evaluates the interpolated
///   nodes beside a sign change, runs in the same rounds as in one process:
///   every part finds the nodes of every brick, evaluates those of its own
///   bricks, and the values are exchanged.
///
/// Why this is exact: a brick's values are its own decisions (which nodes
/// it evaluates, which it interpolates), and f gives a node the same value
/// whichever process evaluates it, its sites summed in the same order.
///
/// The rest of the run (the screens, the fit's trees and scalars, the
/// band's layout, the far field, marching cubes, the topology) is repeated
/// by every process on the whole input.
///
/// Within a process, `tiles` > 1 fills its bricks in that many runs of
/// equal brick counts in Morton order, one after another, each from the
/// sites near its own bricks alone, made for it and freed after it: the
/// same values, without an index of every site at once. 0 chooses
/// (tiles_for()): one tile per points_per_tile of the process's share of
/// the points, at most most_tiles.
struct Band_sharing {
  int part = 0;   ///< this process's part, 0 .. parts − 1
  int parts = 1;  ///< 1: not shared
  int tiles = 0;  ///< this process's bricks filled in this many tiles in turn (1: at once; 0: tiles_for())
  /// From 250k points a process's share on, tiles cost no time and save
  /// the site index's memory (the 1M-point bunny sample at the default
  /// resolution: peak 414 → 302 MiB at 8 tiles); below, their passes over
  /// the points cost more than the index (hound.off: +10% at 4 tiles).
  static constexpr std::size_t points_per_tile = 125000;
  static constexpr int most_tiles = 16;
  /// Every part's bytes, concatenated in part order, for every part. A
  /// collective: every part calls it at the same points of the run, with
  /// its own bytes (MPI_Allgatherv does it). Needed when parts > 1.
  std::function<std::vector<char>(const std::vector<char>& mine)> all_gather;

  bool shared() const { return parts > 1; }
  /// The tiles for a fit of `points` points: `tiles`, or where it is 0 the
  /// automatic count.
  int tiles_for(std::size_t points) const;
  /// Sites made where the bricks ask for them rather than indexed whole,
  /// with `tiles` resolved (not 0).
  bool sites_on_request() const { return shared() || tiles > 1; }
  void validate() const;  ///< \throws Error

  /// This part's share of n items: [first(n), first(n) at the next part).
  std::size_t first(std::size_t n) const { return n * std::size_t(part) / std::size_t(parts); }
  std::size_t end(std::size_t n) const { return n * std::size_t(part + 1) / std::size_t(parts); }
  /// Every part's `mine` (its share of n values, from first(n) to end(n)),
  /// joined in order: the n values, in every part. A collective (`mine`
  /// itself when not shared).
  std::vector<double> gather_shares(const std::vector<double>& mine, std::size_t n) const;
};

}  // namespace mlsurf
