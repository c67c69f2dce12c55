// mlsurf: which bricks of a grid to evaluate, and the signs of everything else.
#pragma once
#include <mlsurf/internal/grid_values.h>

#include <functional>
#include <vector>

namespace mlsurf {

/// \brief The band of bricks around the data that gets the full fit, and a
/// one-brick shell around it whose nodes take a constant sign.
///
/// The space outside the band falls into connected regions of bricks. The
/// region that touches the grid's boundary is outside (+); each enclosed
/// region (the inside of a large solid, or a hollow's cavity) takes the
/// majority sign of the far field at its shell bricks' centres. All nodes of
/// a region then share one sign, so no zero crossing can hide there, and every
/// crossing lies in a cell that marching cubes meshes: the mesh is closed by
/// construction, however the function behaves at the band's edge.
///
/// A hole in the sample wider than the band would let the outer region
/// reach into the shape: with `in_solid` (e.g. f < 0 from
/// Mls_implicit_function_3::negative(), which the hole cap keeps positive in
/// the open), the outer region's bricks on both sides of the solid's surface
/// join the band (`hole_front`), from the band outwards along that surface,
/// so f closes the hole there and the leaked inside is an enclosed region
/// again.
///
/// The region labels and the front's state need an int and a byte per brick
/// (5 bytes per 512 nodes: 10 MiB at 1024³), the only storage that grows
/// with the grid's volume (a flag per brick marks the band first, freed
/// before the labels are made).
struct Narrow_band {
  std::vector<std::uint64_t> band;   ///< sorted brick keys
  std::vector<std::uint64_t> shell;  ///< sorted brick keys, disjoint from band
  std::vector<signed char> shell_sign;  ///< +1 or −1 per shell brick
  /// Sorted keys of the band's bricks that close holes wider than the band
  /// (beyond every point's reach; a subset of `band`).
  std::vector<std::uint64_t> hole_front;
};

/// Which of `xs` lie inside (1) or outside (0) a solid, into `inside`.
using Solid_test = std::function<void(const std::vector<Point>& xs, std::vector<char>& inside)>;

/// \param radius bricks with a node possibly within `radius` of a point are band
/// \param far_field sign source for enclosed regions, at the centres of their
/// shell bricks; called from several threads at once
/// \param in_solid the solid, asked at brick centres beyond the band, a layer
/// of bricks at a time (empty: no hole front)
Narrow_band build_narrow_band(const Grid_3& grid, const std::vector<Point>& points, double radius,
                              const std::function<double(const Point&)>& far_field,
                              const Solid_test& in_solid = {});

/// \brief Allocates the band and shell bricks of `band` in `values` and fills
/// the shell with its sign times `shell_magnitude` (the band's width: the
/// far side of the band is about that far from the surface). The band bricks
/// are left for evaluate_bricks().
void allocate_narrow_band(Grid_values& values, const Narrow_band& band, double shell_magnitude);

}  // namespace mlsurf
