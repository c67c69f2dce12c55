// mlsurf: writing sampled grids for inspection (MeshLab, ParaView).
#pragma once
#include <mlsurf/internal/grid_values.h>

#include <functional>
#include <string>

namespace mlsurf {

/// \brief The evaluated nodes as a PLY point cloud coloured by the sign and
/// magnitude of f: red outside, blue inside, brighter where |f| is small
/// relative to `scale` (pass the support radius). Written whole or not at all.
void write_grid_points(const std::string& path, const Grid_values& values, double scale);

/// \brief Every node of the grid as a legacy VTK volume that ParaView opens:
/// STRUCTURED_POINTS for an axis-aligned grid, STRUCTURED_GRID (explicit
/// node positions) for a rotated one. Nodes outside the stored band take
/// `background(x)` (the function's far-field value).
/// \throws Error when the grid has more than `max_nodes` nodes, or on I/O failure.
void write_grid_volume(const std::string& path, const Grid_values& values,
                       const std::function<double(const Point&)>& background,
                       std::size_t max_nodes = std::size_t(1) << 26);

}  // namespace mlsurf
