// mlsurf: where a closed mesh has handles smaller than a given size.
#pragma once
#include <mlsurf/types.h>

#include <array>
#include <cstdint>
#include <vector>

namespace mlsurf::internal {

/// Genus of a set of a manifold mesh's triangles, a surface with boundary:
/// (2c − b − χ)/2 for c components, b boundary loops and χ = V − E + F,
/// where a vertex counts once per fan of the set's triangles around it (a
/// vertex the set touches from two sides is two vertices).
int patch_genus(const Triangle_mesh& mesh, const std::vector<std::uint32_t>& triangles);

/// \brief The handles of a closed manifold mesh smaller than a block: space
/// is cut into cubic blocks of a given side, and a window of 2×2×2 blocks
/// holds a handle when the mesh's triangles within it (by centroid) have
/// genus above 0. A handle smaller than a block along each axis lies whole
/// in some window; a larger one, such as a torus's own hole, in none.
class Small_handles {
 public:
  /// `threads`: 0 for all cores; the windows found do not depend on it.
  Small_handles(const Triangle_mesh& mesh, double block, int threads = 0);

  bool empty() const { return windows_ == 0; }
  std::size_t windows() const { return windows_; }  ///< windows that hold a handle
  double block() const { return block_; }
  /// 1 inside a window that holds a handle, falling linearly to 0 at
  /// `ramp` (at most a block) from every such window.
  double weight(const Point& x, double ramp) const;
  /// Whether some point of the box [lo, hi] lies within `ramp` of a window
  /// that holds a handle.
  bool near(const Point& lo, const Point& hi, double ramp) const;

 private:
  std::array<long, 3> block_of(const Point& x) const;
  bool marked(long i, long j, long k) const;
  double distance_to_block(const Point& x, long i, long j, long k) const;

  Point origin_;
  double block_ = 0;
  std::size_t windows_ = 0;
  std::vector<std::uint64_t> marked_;  // sorted keys of the blocks of the windows that hold a handle
};

}  // namespace mlsurf::internal
