// mlsurf: point clouds from any CGAL point type, range and property maps.
#pragma once
#include <mlsurf/types.h>

#include <CGAL/number_utils.h>
#include <CGAL/property_map.h>

#include <iterator>
#include <utility>
#include <vector>

namespace mlsurf {

/// \brief A Point_cloud that keeps its rules: one normal per point or none;
/// each normal scaled to unit length, or set to zero and counted in
/// `invalid_normals` where it is zero or not finite.
/// \throws Error when a coordinate is NaN or infinite, or when `normals` is
///   neither empty nor one per point.
Point_cloud make_point_cloud(std::vector<Point> points, std::vector<Vector> normals = {});

/// \brief Merges points at exactly the same position into one, keeping the
/// first one's place: its normal becomes the normalised mean of theirs
/// (unchanged where they all agree, the first's where they cancel). Returns how many
/// points went. Duplicates carry no information and break the data-relative
/// scales: a cloud whose points are each repeated 10 times has a mean
/// nearest-neighbour distance of a tenth of its spacing.
std::size_t merge_duplicate_points(Point_cloud& cloud);

/// \brief The points (and normals) of [first, beyond) read through CGAL
/// property maps, of any CGAL kernel: for example
/// `CGAL::First_of_pair_property_map` and `CGAL::Second_of_pair_property_map`
/// over pairs, or a `CGAL::Point_set_3`'s point_map() and normal_map().
/// \throws Error as make_point_cloud().
template <class Iterator, class PointMap, class NormalMap>
Point_cloud make_point_cloud(Iterator first, Iterator beyond, PointMap point_map, NormalMap normal_map) {
  std::vector<Point> points;
  std::vector<Vector> normals;
  const auto count = std::size_t(std::distance(first, beyond));
  points.reserve(count);
  normals.reserve(count);
  for (Iterator it = first; it != beyond; ++it) {
    const auto& p = get(point_map, *it);
    const auto& n = get(normal_map, *it);
    points.emplace_back(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
    normals.emplace_back(CGAL::to_double(n.x()), CGAL::to_double(n.y()), CGAL::to_double(n.z()));
  }
  return make_point_cloud(std::move(points), std::move(normals));
}

/// The same without normals (mlsurf estimates them where it needs them).
template <class Iterator, class PointMap>
Point_cloud make_point_cloud(Iterator first, Iterator beyond, PointMap point_map) {
  std::vector<Point> points;
  points.reserve(std::size_t(std::distance(first, beyond)));
  for (Iterator it = first; it != beyond; ++it) {
    const auto& p = get(point_map, *it);
    points.emplace_back(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
  }
  return make_point_cloud(std::move(points));
}

}  // namespace mlsurf
