// mlsurf: clean-up after marching cubes.
#pragma once
#include <mlsurf/internal/grid_values.h>
#include <mlsurf/internal/zero_set_projection.h>
#include <mlsurf/types.h>

#include <functional>

namespace mlsurf {

/// \brief Removes the edge-connected components with fewer than
/// `min_fraction` × (triangles of the largest component) triangles, and the
/// vertices no triangle uses any more. `min_fraction` ≤ 0 keeps everything.
/// \returns the number of components removed.
std::size_t remove_small_components(Triangle_mesh& mesh, double min_fraction);

/// \brief Moves each vertex towards f = 0 by project_onto_zero_set(), at
/// most `steps` Newton steps, stopping once |f| is below 1e-6·max_move, the
/// total move bounded by `max_move`. Parallel over vertices.
void project_to_surface(Triangle_mesh& mesh, const Value_and_gradient& f, int steps, double max_move,
                        int threads = 0);

/// ∇f at `n` points that lie close together, into gradients[0..n).
using Cluster_gradient = std::function<void(const Point* xs, std::size_t n, Vector* gradients)>;

/// \brief Per-vertex unit normals ∇f/‖∇f‖, falling back to the area-weighted
/// triangle normals where the gradient vanishes. Vertices are handed to
/// `gradient` in clusters of cubes of side `cluster_size` (the grid's brick),
/// so the neighbour search runs once per cluster; parallel over clusters.
void compute_vertex_normals(Triangle_mesh& mesh, const Cluster_gradient& gradient, double cluster_size,
                            int threads = 0);

/// \brief Per-vertex unit normals from the sampled grid, as Lorensen and
/// Cline do: central differences of the node values give a gradient per node,
/// interpolated trilinearly to the vertex (one-sided differences where a
/// neighbour is not stored). It costs a few lookups per vertex where
/// compute_vertex_normals() refits f; on a grid finer than the spacing the
/// two differ by about a degree. Falls back to the
/// area-weighted triangle normals where the difference vanishes.
void compute_grid_normals(Triangle_mesh& mesh, const Grid_values& values, int threads = 0);

}  // namespace mlsurf
