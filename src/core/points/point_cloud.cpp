// The rules of a Point_cloud, applied once to what a caller or a reader gives.
#include <mlsurf/error.h>
#include <mlsurf/point_cloud.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>

namespace mlsurf {

Point_cloud make_point_cloud(std::vector<Point> points, std::vector<Vector> normals) {
  if (!normals.empty() && normals.size() != points.size())
    throw Error(std::to_string(points.size()) + " points but " + std::to_string(normals.size()) +
                " normals; give one normal per point, or none");
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Point& p = points[i];
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
      throw Error("point " + std::to_string(i) + " has a NaN or infinite coordinate; fix or remove it");
  }
  Point_cloud cloud;
  cloud.points = std::move(points);
  cloud.normals = std::move(normals);
  for (Vector& n : cloud.normals) {
    const double length = std::sqrt(n.squared_length());
    if (std::isfinite(length) && length > 1e-30) {
      n = n / length;
    } else {
      n = Vector(0, 0, 0);
      ++cloud.invalid_normals;
    }
  }
  return cloud;
}

std::size_t merge_duplicate_points(Point_cloud& cloud) {
  const std::size_t n = cloud.size();
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return cloud.points[a] < cloud.points[b] || (cloud.points[a] == cloud.points[b] && a < b);
  });
  std::vector<std::uint32_t> keeper(n);  // each point's first copy
  std::size_t merged = 0;
  for (std::size_t q = 0; q < n; ++q) {
    const bool repeat = q > 0 && cloud.points[order[q]] == cloud.points[order[q - 1]];
    keeper[order[q]] = repeat ? keeper[order[q - 1]] : order[q];
    merged += repeat;
  }
  if (merged == 0) return 0;
  const bool normals = cloud.has_normals();
  std::vector<Vector> sums;
  std::vector<char> differ;  // copies whose normals are not all the first's: those take the mean
  if (normals) {
    sums.assign(n, CGAL::NULL_VECTOR);
    differ.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      sums[keeper[i]] = sums[keeper[i]] + cloud.normals[i];
      if (cloud.normals[i] != cloud.normals[keeper[i]]) differ[keeper[i]] = 1;
    }
  }
  Point_cloud out;
  out.points.reserve(n - merged);
  if (normals) out.normals.reserve(n - merged);
  for (std::size_t i = 0; i < n; ++i) {
    if (keeper[i] != i) continue;
    out.points.push_back(cloud.points[i]);
    if (!normals) continue;
    const double length = std::sqrt(sums[i].squared_length());
    const Vector n_i = !differ[i] || !(length > 1e-12) ? cloud.normals[i] : sums[i] / length;
    if (n_i == CGAL::NULL_VECTOR) ++out.invalid_normals;
    out.normals.push_back(n_i);
  }
  cloud = std::move(out);
  return merged;
}

}  // namespace mlsurf
