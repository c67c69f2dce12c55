// mlsurf: what a point cloud looks like, and whether it can be reconstructed.
#pragma once
#include <mlsurf/point_index.h>
#include <mlsurf/types.h>

#include <CGAL/Bbox_3.h>

#include <array>

namespace mlsurf {

/// \brief Centroid and principal axes of a point set: `axes` are unit,
/// orthogonal, sorted by decreasing variance, and right-handed
/// (axes[2] = axes[0] × axes[1]), so a frame built on them never mirrors.
struct Principal_axes {
  Point centroid;
  std::array<Vector, 3> axes;
  std::array<double, 3> variances{};  ///< along each axis, length²
};

/// \throws Error when `points` is empty.
Principal_axes principal_axes(const std::vector<Point>& points);

struct Cloud_statistics {
  std::size_t points = 0;
  CGAL::Bbox_3 bbox;
  double diagonal = 0;           ///< bounding-box diagonal
  double mean_spacing = 0;       ///< mean nearest-neighbour distance, see mean_spacing()
  std::size_t duplicates = 0;    ///< see count_duplicates()
  bool has_normals = false;
  std::size_t invalid_normals = 0;
  Principal_axes principal;
};

/// Number of points at exactly the position of another, earlier point.
std::size_t count_duplicates(const std::vector<Point>& points);

/// Every statistic; `index` holds cloud.points.
Cloud_statistics compute_statistics(const Point_cloud& cloud, const Point_index& index);
/// Every statistic but the mean spacing, left 0: those that need no
/// neighbour search, so they can be found while the index is being built.
Cloud_statistics compute_shape_statistics(const Point_cloud& cloud);

/// The extents (bounding-box diagonals) mlsurf reconstructs; see
/// require_reconstructible().
inline constexpr double smallest_extent = 1e-31, largest_extent = 1e31;

/// \brief Refuses a cloud no closed surface can come from, with a message
/// that says why and what to do: fewer than `minimum_points` distinct points,
/// an extent outside [smallest_extent, largest_extent], all points
/// identical, collinear or coplanar, or (when `needs_normals`) missing or
/// invalid normals.
/// \throws Error
void require_reconstructible(const Point_cloud& cloud, const Cloud_statistics& stats, bool needs_normals,
                             std::size_t minimum_points = 10);

}  // namespace mlsurf
