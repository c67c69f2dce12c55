#include <mlsurf/error.h>
#include <mlsurf/outliers.h>
#include <mlsurf/point_index.h>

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

namespace {

// Whether a strided subset of the cloud holds a point whose RMS distance to
// its k nearest others exceeds `distance` × the subset's mean distance to
// them: the two measures CGAL's removal compares.
bool screen_finds_outliers(const Point_cloud& cloud, const Point_index& index, const Outlier_options& options) {
  const std::size_t n = cloud.size(), stride = std::max<std::size_t>(1, (n + options.screen_samples - 1) / options.screen_samples);
  const std::ptrdiff_t count = std::ptrdiff_t((n + stride - 1) / stride);
  std::vector<double> mean(std::size_t(count), 0.0), rms(std::size_t(count), 0.0);
#pragma omp parallel
  {
    std::vector<std::size_t> near;
#pragma omp for schedule(static)
    for (std::ptrdiff_t s = 0; s < count; ++s) {
      const Point& p = cloud.points[std::size_t(s) * stride];
      index.k_nearest(p, options.k + 1, near);  // the point itself first
      double sum = 0, sum2 = 0;
      for (std::size_t j = 1; j < near.size(); ++j) {
        const double d2 = CGAL::squared_distance(p, index.point(near[j]));
        sum += std::sqrt(d2), sum2 += d2;
      }
      const double others = double(std::max<std::size_t>(near.size() - 1, 1));
      mean[std::size_t(s)] = sum / others;
      rms[std::size_t(s)] = std::sqrt(sum2 / others);
    }
  }
  double average = 0;
  for (double m : mean) average += m;
  average /= double(mean.size());
  return std::any_of(rms.begin(), rms.end(), [&](double r) { return r > options.distance * average; });
}

}  // namespace

bool may_have_outliers(const Point_cloud& cloud, const Point_index& index, const Outlier_options& options) {
  options.validate();
  if (index.size() != cloud.size()) throw Error("may_have_outliers: the index holds another number of points than the cloud");
  if (cloud.size() <= options.k + 1) return false;
  return options.screen_samples == 0 || screen_finds_outliers(cloud, index, options);
}

bool may_have_outliers(const Point_cloud& cloud, const Outlier_options& options) {
  options.validate();
  if (cloud.size() <= options.k + 1) return false;
  return options.screen_samples == 0 || screen_finds_outliers(cloud, Point_index(cloud.points), options);
}

std::size_t remove_outliers(Point_cloud& cloud, const Outlier_options& options) {
  options.validate();
  if (cloud.size() <= options.k + 1) return 0;
  if (options.screen_samples > 0 && !screen_finds_outliers(cloud, Point_index(cloud.points), options)) return 0;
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
