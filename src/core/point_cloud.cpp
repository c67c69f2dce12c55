// The rules of a Point_cloud, applied once to what a caller or a reader gives.
#include <mlsurf/error.h>
#include <mlsurf/point_cloud.h>

#include <cmath>
#include <string>

namespace mlsurf {

Point_cloud make_point_cloud(std::vector<Point_3> points, std::vector<Vector_3> normals) {
  if (!normals.empty() && normals.size() != points.size())
    throw Error(std::to_string(points.size()) + " points but " + std::to_string(normals.size()) +
                " normals; give one normal per point, or none");
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Point_3& p = points[i];
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
      throw Error("point " + std::to_string(i) + " has a NaN or infinite coordinate; fix or remove it");
  }
  Point_cloud cloud;
  cloud.points = std::move(points);
  cloud.normals = std::move(normals);
  for (Vector_3& n : cloud.normals) {
    const double length = std::sqrt(n.squared_length());
    if (std::isfinite(length) && length > 1e-30) {
      n = n / length;
    } else {
      n = Vector_3(0, 0, 0);
      ++cloud.invalid_normals;
    }
  }
  return cloud;
}

}  // namespace mlsurf
