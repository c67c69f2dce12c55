#include <mlsurf/scale_estimation.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace mlsurf {

std::vector<double> point_noise(const Point_index& index, const std::vector<std::size_t>& points, std::size_t k) {
  std::vector<double> noise(points.size(), 0.0);
#pragma omp parallel
  {
    std::vector<std::size_t> near;
#pragma omp for schedule(dynamic, 256)
    for (std::size_t s = 0; s < points.size(); ++s) {
      index.k_nearest(index.point(points[s]), k + 1, near);  // the point itself among them
      const std::size_t m = near.size();
      if (m < 10) continue;  // too few to leave residuals beyond the quadric's six terms
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      Eigen::MatrixXd q(3, Eigen::Index(m));
      for (std::size_t j = 0; j < m; ++j) {
        const Point_3& p = index.point(near[j]);
        q.col(Eigen::Index(j)) << p.x(), p.y(), p.z();
        mean += q.col(Eigen::Index(j));
      }
      mean /= double(m);
      q.colwise() -= mean;
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> frame(q * q.transpose());
      const Eigen::Matrix3d axes = frame.eigenvectors();  // column 0: the normal direction
      const Eigen::MatrixXd local = axes.transpose() * q;
      const double scale = std::sqrt(std::max(frame.eigenvalues()(2), 1e-300) / double(m));
      Eigen::MatrixXd basis(Eigen::Index(m), 6);
      for (Eigen::Index j = 0; j < Eigen::Index(m); ++j) {
        const double x = local(1, j) / scale, y = local(2, j) / scale;  // well conditioned at any scale
        basis.row(j) << 1, x, y, x * x, x * y, y * y;
      }
      const Eigen::VectorXd height = local.row(0).transpose();
      const Eigen::VectorXd coefficients = basis.colPivHouseholderQr().solve(height);
      const double residual = (basis * coefficients - height).squaredNorm();
      noise[s] = std::sqrt(residual / double(m - 6));
    }
  }
  return noise;
}

double estimate_noise(const Point_index& index, std::size_t samples, std::size_t k) {
  const std::size_t n = index.size();
  const std::size_t stride = std::max<std::size_t>(1, (n + samples - 1) / std::max<std::size_t>(samples, 1));
  std::vector<std::size_t> chosen;
  for (std::size_t i = 0; i < n; i += stride) chosen.push_back(i);
  std::vector<double> noise = point_noise(index, chosen, k);
  if (noise.empty()) return 0;
  const auto middle = noise.begin() + std::ptrdiff_t(noise.size() / 2);
  std::nth_element(noise.begin(), middle, noise.end());
  return *middle;
}

}  // namespace mlsurf
