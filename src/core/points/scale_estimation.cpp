#include <mlsurf/scale_estimation.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace mlsurf {

namespace {

// The scatter (see point_scatter) of the first m of `near`, closest first.
double scatter(const Point_index& index, const std::vector<std::size_t>& near, std::size_t m) {
  m = std::min(m, near.size());
  if (m < 10) return 0;  // too few to leave residuals beyond the quadric's six terms
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::MatrixXd q(3, Eigen::Index(m));
  for (std::size_t j = 0; j < m; ++j) {
    const Point& p = index.point(near[j]);
    q.col(Eigen::Index(j)) << p.x(), p.y(), p.z();
    mean += q.col(Eigen::Index(j));
  }
  mean /= double(m);
  q.colwise() -= mean;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> frame(q * q.transpose());
  const Eigen::MatrixXd local = frame.eigenvectors().transpose() * q;  // row 0: along the normal
  const double scale = std::sqrt(std::max(frame.eigenvalues()(2), 1e-300) / double(m));
  Eigen::MatrixXd basis(Eigen::Index(m), 6);
  for (Eigen::Index j = 0; j < Eigen::Index(m); ++j) {
    const double x = local(1, j) / scale, y = local(2, j) / scale;  // well conditioned at any scale
    basis.row(j) << 1, x, y, x * x, x * y, y * y;
  }
  const Eigen::VectorXd height = local.row(0).transpose();
  const Eigen::VectorXd coefficients = basis.colPivHouseholderQr().solve(height);
  return std::sqrt((basis * coefficients - height).squaredNorm() / double(m - 6));
}

double median(std::vector<double> values) {
  if (values.empty()) return 0;
  const auto middle = values.begin() + std::ptrdiff_t(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

}  // namespace

std::vector<double> point_scatter(const Point_index& index, const std::vector<std::size_t>& points, std::size_t k) {
  std::vector<double> result(points.size(), 0.0);
  const std::ptrdiff_t count = std::ptrdiff_t(points.size());
#pragma omp parallel
  {
    std::vector<std::size_t> near;
#pragma omp for schedule(dynamic, 256)
    for (std::ptrdiff_t s = 0; s < count; ++s) {
      index.k_nearest(index.point(points[std::size_t(s)]), k + 1, near);  // the point itself among them
      result[std::size_t(s)] = scatter(index, near, k + 1);
    }
  }
  return result;
}

Noise_estimate estimate_noise(const Point_index& index, std::size_t samples) {
  const std::size_t n = index.size();
  // Both scales would be the whole cloud, whose scatter is its shape's
  // however it grows (a 30-point sphere's grows 1.24x): no reading.
  if (n <= Noise_estimate::large_k) return {};
  const std::size_t stride = std::max<std::size_t>(1, (n + samples - 1) / std::max<std::size_t>(samples, 1));
  const std::ptrdiff_t count = std::ptrdiff_t((n + stride - 1) / stride);
  std::vector<double> small(std::size_t(count), 0.0), large(std::size_t(count), 0.0);
#pragma omp parallel
  {
    std::vector<std::size_t> near;
#pragma omp for schedule(dynamic, 256)
    for (std::ptrdiff_t s = 0; s < count; ++s) {
      // One search serves both scales: the small neighbourhood is the large one's closest part.
      index.k_nearest(index.point(std::size_t(s) * stride), Noise_estimate::large_k + 1, near);
      small[std::size_t(s)] = scatter(index, near, Noise_estimate::small_k + 1);
      large[std::size_t(s)] = scatter(index, near, Noise_estimate::large_k + 1);
    }
  }
  Noise_estimate estimate;
  estimate.small_scale = median(std::move(small));
  estimate.sigma = median(std::move(large));
  return estimate;
}

}  // namespace mlsurf
