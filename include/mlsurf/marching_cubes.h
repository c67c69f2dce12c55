// mlsurf: a topologically consistent marching cubes on sparse grid values.
#pragma once
#include <mlsurf/internal/grid_values.h>
#include <mlsurf/types.h>

namespace mlsurf {

/// \brief Extracts the iso-surface {f = iso} of the stored values.
///
/// A cell is meshed when all eight corners are stored. Nodes with value ≥ iso
/// count as outside, values < iso (and only those) as inside.
/// - Every grid edge with a sign change gives exactly one vertex, shared by
///   the (up to four) cells around that edge. The vertex is placed by linear
///   interpolation, kept at least 1e-3 of the edge from either node, so a node
///   value equal to iso never makes zero-area triangles or coincident vertices.
/// - Each cube face's contour segments are decided from that face's four
///   values alone (the asymptotic decider on ambiguous faces), so two cells
///   sharing a face always agree; the segments of a cell form closed loops,
///   each triangulated as a fan, or around an added centre vertex where a fan
///   diagonal would lie on an ambiguous face. Instead of the 256-case table of
///   Lorensen and Cline, which is not consistent across ambiguous faces, this
///   gives a closed, edge- and vertex-manifold surface wherever the zero set
///   stays inside the meshed cells.
/// - Triangles are oriented counter-clockwise seen from outside (from ≥ iso).
///
/// Runs of bricks are meshed on `threads` threads (0: all cores) and joined
/// in slot order; the output does not depend on the thread count.
Triangle_mesh marching_cubes(const Grid_values& values, double iso = 0.0, int threads = 0);

}  // namespace mlsurf
