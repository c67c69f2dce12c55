#include <mlsurf/error.h>
#include <mlsurf/internal/statistics.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace mlsurf {

Principal_axes principal_axes(const std::vector<Point>& points) {
  if (points.empty()) throw Error("principal axes of an empty point set");
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Point& p : points) mean += Eigen::Vector3d(p.x(), p.y(), p.z());
  mean /= double(points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Point& p : points) {
    Eigen::Vector3d d = Eigen::Vector3d(p.x(), p.y(), p.z()) - mean;
    covariance += d * d.transpose();
  }
  covariance /= double(points.size());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  Principal_axes result;
  result.centroid = Point(mean.x(), mean.y(), mean.z());
  for (int k = 0; k < 3; ++k) {  // eigenvalues come in increasing order
    const Eigen::Vector3d v = solver.eigenvectors().col(2 - k);
    result.axes[k] = Vector(v.x(), v.y(), v.z());
    result.variances[k] = std::max(0.0, solver.eigenvalues()(2 - k));
  }
  result.axes[2] = CGAL::cross_product(result.axes[0], result.axes[1]);
  return result;
}

std::size_t count_duplicates(const std::vector<Point>& points) {
  std::vector<Point> sorted = points;
  std::sort(sorted.begin(), sorted.end());
  std::size_t duplicates = 0;
  for (std::size_t i = 1; i < sorted.size(); ++i) duplicates += sorted[i] == sorted[i - 1];
  return duplicates;
}

Cloud_statistics compute_statistics(const Point_cloud& cloud, const Point_index& index) {
  Cloud_statistics s = compute_shape_statistics(cloud);
  s.mean_spacing = mean_spacing(index);
  return s;
}

Cloud_statistics compute_shape_statistics(const Point_cloud& cloud) {
  Cloud_statistics s;
  s.points = cloud.size();
  s.bbox = CGAL::bbox_3(cloud.points.begin(), cloud.points.end());
  s.diagonal = std::sqrt(CGAL::square(s.bbox.xmax() - s.bbox.xmin()) + CGAL::square(s.bbox.ymax() - s.bbox.ymin()) +
                         CGAL::square(s.bbox.zmax() - s.bbox.zmin()));
  s.has_normals = cloud.has_normals();
  s.invalid_normals = cloud.invalid_normals;
  s.principal = principal_axes(cloud.points);
  s.duplicates = count_duplicates(cloud.points);
  return s;
}

void require_reconstructible(const Point_cloud& cloud, const Cloud_statistics& stats, bool needs_normals,
                             std::size_t minimum_points) {
  const std::size_t distinct = stats.points - stats.duplicates;
  if (distinct < minimum_points)
    throw Error("only " + std::to_string(distinct) + " distinct points; a surface needs at least " +
                std::to_string(minimum_points));
  // The grid holds f as float, and the fits form powers of lengths up to the
  // eighth: far beyond these extents they overflow to inf or sink into
  // denormals, which merge vertices. Within them the mesh follows the scale
  // (test/test_reconstruct.cpp, Reconstruct.TheMeshFollowsTheScale).
  if (stats.diagonal > 0 && !(stats.diagonal >= smallest_extent && stats.diagonal <= largest_extent)) {
    char text[200];
    std::snprintf(text, sizeof text, "the points span %.3g (bounding-box diagonal); mlsurf reconstructs extents "
                  "from %g to %g", stats.diagonal, smallest_extent, largest_extent);
    throw Error(std::string(text) + ": scale the points into that range, for example to metres or millimetres");
  }
  const auto& v = stats.principal.variances;
  // Relative to the largest variance, so the test is scale-free; 1e-12 is far
  // above double rounding of float input yet below any real thin shape.
  if (!(v[0] > 0)) throw Error("all points are at the same position; nothing to reconstruct");
  // Clusters far apart look the same from their variances: name both.
  const auto across = [&](int axis) {
    char text[160];
    std::snprintf(text, sizeof text, " (their spread across it is %.2g of their extent; clusters farther apart than "
                  "a million times their size look the same: reconstruct each on its own)", std::sqrt(v[axis] / v[0]));
    return std::string(text);
  };
  if (v[1] < 1e-12 * v[0])
    throw Error("the points lie on a line" + across(1) + "; a closed surface needs points spread over a 3D shape");
  if (v[2] < 1e-12 * v[0])
    throw Error("the points lie in a plane" + across(2) + "; a closed surface needs points spread over a 3D shape "
                "(an open patch cannot be made watertight)");
  if (needs_normals && !cloud.has_normals())
    throw Error("the input has no normals; estimate them first (mlsurf normals, mlsurf reconstruct "
                "--estimate-normals, or estimate_normals()) or give a file with normals");
  if (needs_normals && cloud.normals.size() != cloud.size())
    throw Error("the cloud has " + std::to_string(cloud.normals.size()) + " normals for " +
                std::to_string(cloud.size()) + " points; give one normal per point");
  if (needs_normals) {
    std::size_t zero = 0;
    for (std::size_t i = 0; i < cloud.normals.size(); ++i) {
      const double length2 = cloud.normals[i].squared_length();
      if (length2 == 0) {
        ++zero;
      } else if (!(std::abs(length2 - 1) < 1e-6)) {  // NaN fails too
        throw Error("normal " + std::to_string(i) + " has length " + std::to_string(std::sqrt(length2)) +
                    "; normals must be unit length (read_points() normalises them)");
      }
    }
    if (zero > 0 || cloud.invalid_normals > 0)
      throw Error(std::to_string(std::max(zero, cloud.invalid_normals)) + " of " + std::to_string(cloud.size()) +
                  " points have a missing, zero or non-finite normal; fix or remove them, or re-estimate the normals");
  }
}

}  // namespace mlsurf
