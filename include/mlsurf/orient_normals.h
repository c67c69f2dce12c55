// mlsurf: normal orientation in the style of CGAL's Point_set_processing_3.
#pragma once
#include <mlsurf/normals.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/number_utils.h>

#include <vector>

namespace mlsurf {

/// \brief Orients the normals of `points` in place, as CGAL's
/// `mst_orient_normals(points, k, np)` does, by mlsurf's orientation
/// (orient_normals() above): a spanning tree whose cost also penalises edges
/// that leave the tangent planes, grown from seeds whose side a flood fill
/// settles (doc/normals.md has how it compares with CGAL's MST).
///
/// `np` names the `point_map` (default: the identity) and the `normal_map`
/// (required), of any CGAL kernel. Only the signs change: a normal is
/// negated or left as it is.
/// \returns `points.end()`: unlike CGAL's MST, every point is oriented, so
///   the range of points it could not orient, which CGAL's returns, is empty.
/// \throws Error as orient_normals().
template <class PointRange, class NamedParameters>
typename PointRange::iterator orient_normals(PointRange& points, unsigned k, const NamedParameters& np) {
  using Helper = CGAL::Point_set_processing_3_np_helper<PointRange, NamedParameters>;
  static_assert(Helper::has_normal_map(), "orient_normals needs a normal_map named parameter");
  const auto point_map = Helper::get_point_map(points, np);
  const auto normal_map = Helper::get_normal_map(points, np);
  std::vector<Point> positions;
  std::vector<Vector> normals;
  for (const auto& item : points) {
    const auto& p = get(point_map, item);
    const auto& n = get(normal_map, item);
    positions.emplace_back(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
    normals.emplace_back(CGAL::to_double(n.x()), CGAL::to_double(n.y()), CGAL::to_double(n.z()));
  }
  const std::vector<Vector> given = normals;
  orient_normals(positions, normals, int(k));
  std::size_t i = 0;
  for (auto& item : points) {
    if (normals[i] * given[i] < 0) put(normal_map, item, -get(normal_map, item));
    ++i;
  }
  return points.end();
}

}  // namespace mlsurf
