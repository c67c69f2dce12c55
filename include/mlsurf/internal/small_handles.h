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

/// The genus a closed manifold mesh has by its Euler characteristic:
/// c − (V − F/2)/2 over its c vertex-connected components (E = 3F/2). A
/// quick look, far cheaper than analyze_topology(), that tells whether the
/// handle search can have anything to do; meaningless on an open mesh.
int closed_mesh_genus(const Triangle_mesh& mesh);

/// \brief The handles of a closed manifold mesh smaller than a window:
/// space is cut into cubic blocks of a given side, and a window of 2×2×2
/// blocks holds a handle when the mesh's triangles within it (by centroid)
/// have genus of their own, or when one of their pieces is a tube whose two
/// ends meet outside the window (a bridge between two sheets). A handle
/// smaller than a block along each axis lies whole in some window, and so
/// does the cross-section of a tube thinner than a block; a torus whose
/// tube is thicker than a window has no small handle.
class Small_handles {
 public:
  /// `threads`: 0 for all cores; the windows found do not depend on it. A
  /// mesh with a NaN or infinite coordinate has none.
  Small_handles(const Triangle_mesh& mesh, double block, int threads = 0);

  bool empty() const { return windows_.empty(); }
  /// The windows that hold a handle, by their lowest corner, in
  /// increasing x, then y, then z of their keys.
  const std::vector<Point>& windows() const { return windows_; }
  /// The blocks' side: a window spans two along each axis. At least the
  /// side asked for, more on a mesh too large for the blocks' keys.
  double block() const { return block_; }

 private:
  std::vector<Point> windows_;
  double block_ = 0;
};

}  // namespace mlsurf::internal
