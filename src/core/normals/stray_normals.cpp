// Given normals that fit neither their neighbourhood's plane nor a face of
// their own, replaced by the plane's normal.
#include <mlsurf/error.h>
#include <mlsurf/normals.h>
#include <mlsurf/stray_normals.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <vector>

namespace mlsurf {

void Stray_normal_options::validate() const {
  if (!(plane_angle > 0 && plane_angle < 90)) throw Error("the stray normals' plane angle must be in (0, 90) degrees");
  if (!(tangent_angle > 0 && tangent_angle < 90))
    throw Error("the stray normals' tangent angle must be in (0, 90) degrees");
  if (!(tangent_share >= 0 && tangent_share <= 1)) throw Error("the stray normals' tangent share must be in 0..1");
  if (!(patch_angle > 0 && patch_angle < 90)) throw Error("the stray normals' patch angle must be in (0, 90) degrees");
  if (plane_k != 0 && (plane_k < 3 || plane_k > 1000))
    throw Error("the stray normals' plane neighbour count must be in 3..1000 (or 0: from the data)");
  if (neighbours < 3 || neighbours > 1000) throw Error("the stray normals' neighbour count must be in 3..1000");
  if (!(screen_share >= 0 && screen_share <= 1)) throw Error("the stray normals' screen share must be in 0..1");
}

namespace {

constexpr double degrees = 3.14159265358979323846 / 180;

struct Stray_test {
  const Point_cloud& cloud;
  const Point_index& index;
  const Stray_normal_options& options;
  std::size_t plane_k;  // neighbours of the plane fit, the point itself excluded
  double plane_cos = std::cos(options.plane_angle * degrees);
  double tangent_sin = std::sin(options.tangent_angle * degrees);
  double patch_cos = std::cos(options.patch_angle * degrees);

  // The unit normal of the plane fitted to i's neighbourhood where i's
  // normal strays from it; the null vector where it does not (or i has no
  // normal, or no plane).
  Vector stray_plane_normal(std::size_t i, std::vector<std::size_t>& near) const {
    const Vector& n = cloud.normals[i];
    if (n == CGAL::NULL_VECTOR) return CGAL::NULL_VECTOR;
    const Point& p = cloud.points[i];
    index.k_nearest(p, plane_k + 1, near);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t j : near) mean += Eigen::Vector3d(index.point(j).x(), index.point(j).y(), index.point(j).z());
    mean /= double(near.size());
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (std::size_t j : near) {
      const Eigen::Vector3d d = Eigen::Vector3d(index.point(j).x(), index.point(j).y(), index.point(j).z()) - mean;
      covariance += d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
    solver.computeDirect(covariance);
    const Eigen::Vector3d e = solver.eigenvectors().col(0).normalized();
    const Vector plane(e.x(), e.y(), e.z());
    if (!(std::abs(plane * n) < plane_cos)) return CGAL::NULL_VECTOR;  // near the plane's normal, or no plane
    // The search returns the nearest first, the point itself among them.
    // A face of its own: enough of its nearest lie in its tangent plane.
    // A patch of its own: the axis its nearest normals share (sign-free,
    // the principal direction of the sum of n_j n_jᵀ) lies near it.
    Eigen::Matrix3d spread = Eigen::Matrix3d::Zero();
    std::size_t in_plane = 0, counted = 0;
    for (std::size_t j : near) {
      if (counted == options.neighbours) break;
      const Vector e_ij = index.point(j) - p;
      const double length = std::sqrt(e_ij.squared_length());
      if (j == i || length == 0) continue;
      ++counted;
      in_plane += std::abs(n * e_ij) < tangent_sin * length;
      const Eigen::Vector3d m(cloud.normals[j].x(), cloud.normals[j].y(), cloud.normals[j].z());
      spread += m * m.transpose();
    }
    if (!(double(in_plane) < options.tangent_share * double(counted))) return CGAL::NULL_VECTOR;
    solver.computeDirect(spread);
    const Eigen::Vector3d axis = solver.eigenvectors().col(2);
    return std::abs(axis.x() * n.x() + axis.y() * n.y() + axis.z() * n.z()) > patch_cos ? plane : CGAL::NULL_VECTOR;
  }
};

// The neighbours of the plane fit: as many as the normal estimate takes.
std::size_t plane_neighbours(const Point_index& index, const Stray_normal_options& options) {
  const int chosen = options.plane_k > 0 ? options.plane_k : Normal_estimation_options::auto_k(index);
  const std::size_t k = std::max(std::size_t(chosen), options.neighbours);
  return std::min(k, index.size() - 1);
}

bool too_few(const Point_cloud& cloud, const Point_index& index, const Stray_normal_options& options) {
  options.validate();
  if (index.size() != cloud.size()) throw Error("stray normals: the index holds another number of points than the cloud");
  return !cloud.has_normals() || cloud.size() <= std::max<std::size_t>(options.neighbours, 12) + 1;
}

bool screen_finds_strays(const Stray_test& test) {
  const std::size_t n = test.cloud.size(), samples = test.options.screen_samples;
  if (samples == 0) return true;  // test them all
  const std::size_t stride = (n + samples - 1) / samples;
  const std::ptrdiff_t count = std::ptrdiff_t((n + stride - 1) / stride);
  std::size_t strays = 0;
#pragma omp parallel reduction(+ : strays)
  {
    std::vector<std::size_t> near;
#pragma omp for schedule(static)
    for (std::ptrdiff_t s = 0; s < count; ++s)
      strays += test.stray_plane_normal(std::size_t(s) * stride, near) != CGAL::NULL_VECTOR;
  }
  return strays > 0 && double(strays) >= test.options.screen_share * double(count);
}

}  // namespace

bool may_have_stray_normals(const Point_cloud& cloud, const Point_index& index, const Stray_normal_options& options) {
  if (too_few(cloud, index, options)) return false;
  return screen_finds_strays(Stray_test{cloud, index, options, plane_neighbours(index, options)});
}

std::size_t replace_stray_normals(Point_cloud& cloud, const Point_index& index, const Stray_normal_options& options) {
  if (too_few(cloud, index, options)) return 0;
  const std::size_t n = cloud.size();
  const Stray_test test{cloud, index, options, plane_neighbours(index, options)};
  if (!screen_finds_strays(test)) return 0;

  std::vector<Vector> plane(n, CGAL::NULL_VECTOR);
#pragma omp parallel
  {
    std::vector<std::size_t> near;
#pragma omp for schedule(dynamic, 1024)
    for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(n); ++i) plane[std::size_t(i)] = test.stray_plane_normal(std::size_t(i), near);
  }
  // Each stray takes the side its kept neighbours favour: decided on the
  // given normals alone, so the order of replacement does not matter.
  std::vector<Vector> replaced = cloud.normals;
  std::size_t count = 0;
#pragma omp parallel reduction(+ : count)
  {
    std::vector<std::size_t> near;
#pragma omp for schedule(dynamic, 256)
    for (std::ptrdiff_t s = 0; s < std::ptrdiff_t(n); ++s) {
      const std::size_t i = std::size_t(s);
      if (plane[i] == CGAL::NULL_VECTOR) continue;
      index.k_nearest(cloud.points[i], options.neighbours + 1, near);
      double vote = 0;
      for (std::size_t j : near)
        if (j != i && plane[j] == CGAL::NULL_VECTOR) vote += plane[i] * cloud.normals[j];
      if (vote == 0) vote = plane[i] * cloud.normals[i];
      replaced[i] = vote < 0 ? -plane[i] : plane[i];
      ++count;
    }
  }
  cloud.normals = std::move(replaced);
  return count;
}

std::size_t replace_stray_normals(Point_cloud& cloud, const Stray_normal_options& options) {
  options.validate();
  if (!cloud.has_normals() || cloud.size() == 0) return 0;
  return replace_stray_normals(cloud, Point_index(cloud.points), options);
}

}  // namespace mlsurf
