#include <mlsurf/error.h>
#include <mlsurf/outliers.h>

#include <CGAL/compute_average_spacing.h>
#include <CGAL/property_map.h>
#include <CGAL/remove_outliers.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace mlsurf {

void Outlier_options::validate() const {
  if (k < 1 || k > 1000) throw Error("the outlier test's neighbour count must be in 1..1000");
  if (!(distance > 1) || !std::isfinite(distance)) throw Error("the outlier distance must exceed 1 x the mean");
}

std::size_t remove_outliers(Point_cloud& cloud, const Outlier_options& options) {
  options.validate();
  if (cloud.size() <= options.k + 1) return 0;
  std::vector<std::size_t> indices(cloud.size());
  std::iota(indices.begin(), indices.end(), std::size_t(0));
  const auto points = CGAL::parameters::point_map(CGAL::make_property_map(cloud.points));
  const double mean = CGAL::compute_average_spacing<CGAL::Parallel_if_available_tag>(indices, unsigned(options.k), points);
  if (!(mean > 0)) return 0;
  const auto first_outlier = CGAL::remove_outliers<CGAL::Parallel_if_available_tag>(
      indices, unsigned(options.k),
      CGAL::parameters::point_map(CGAL::make_property_map(cloud.points))
          .threshold_percent(100)
          .threshold_distance(options.distance * mean));
  const std::size_t removed = std::size_t(indices.end() - first_outlier);
  if (removed == 0) return 0;
  indices.erase(first_outlier, indices.end());
  std::sort(indices.begin(), indices.end());  // keep the input's order
  Point_cloud kept;
  kept.points.reserve(indices.size());
  for (std::size_t i : indices) kept.points.push_back(cloud.points[i]);
  if (cloud.has_normals()) {
    kept.normals.reserve(indices.size());
    for (std::size_t i : indices) {
      kept.normals.push_back(cloud.normals[i]);
      kept.invalid_normals += cloud.normals[i] == CGAL::NULL_VECTOR;
    }
  }
  cloud = std::move(kept);
  return removed;
}

}  // namespace mlsurf
