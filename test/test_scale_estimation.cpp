// The noise estimate: σ of Gaussian noise on smooth analytic shapes, near
// zero on exact samples, and the same at any scale.
#include <mlsurf/point_index.h>
#include <mlsurf/scale_estimation.h>
#include <mlsurf/shapes.h>

#include "test_support.h"

#include <cmath>

using namespace mlsurf;

namespace {

double noise_of(const Analytic_shape& shape, std::size_t count, double relative_noise, double scale = 1) {
  Sample_options o;
  o.count = count;
  o.noise = relative_noise;
  Point_cloud c = sample_shape(shape, o);
  for (Point& p : c.points) p = Point(scale * p.x(), scale * p.y(), scale * p.z());
  return estimate_noise(Point_index(c.points)).sigma;
}

double diagonal(const Analytic_shape& shape) {
  const CGAL::Bbox_3 b = shape.bbox();
  return std::sqrt(CGAL::square(b.xmax() - b.xmin()) + CGAL::square(b.ymax() - b.ymin()) +
                   CGAL::square(b.zmax() - b.zmin()));
}

}  // namespace

TEST(ScaleEstimation, NoiseOfKnownSigmaOnASphereAndATorus) {
  for (const char* name : {"sphere", "torus"}) {
    const auto shape = make_shape(name);
    for (double sigma : {0.001, 0.0025, 0.005}) {
      Sample_options o;
      o.count = 50000;
      o.noise = sigma;
      const Noise_estimate e = estimate_noise(Point_index(sample_shape(*shape, o).points));
      EXPECT_TRUE(e.is_noise()) << name << " at σ = " << sigma << ": growth " << e.growth();
      const double estimate = e.sigma;
      EXPECT_NEAR(estimate / (sigma * diagonal(*shape)), 1.0, 0.08) << name << " at σ = " << sigma;
    }
  }
}

TEST(ScaleEstimation, AnExactSampleHasNearlyNoNoise) {
  const auto sphere = make_sphere();
  Sample_options o;
  o.count = 20000;
  const Point_cloud c = sample_shape(*sphere, o);
  const Point_index index(c.points);
  const Noise_estimate e = estimate_noise(index);
  EXPECT_LT(e.sigma, 0.05 * mean_spacing(index));
  EXPECT_FALSE(e.is_noise()) << "the scatter grows " << e.growth() << "x: shape, not noise";
}

TEST(ScaleEstimation, ScaleInvariant) {
  const auto torus = make_torus();
  const double unit = noise_of(*torus, 20000, 0.003);
  for (double scale : {1e-6, 1e6}) EXPECT_NEAR(noise_of(*torus, 20000, 0.003, scale) / scale, unit, 1e-6 * unit);
}

TEST(ScaleEstimation, PerPointScatterAgreesWithTheCloudsMedian) {
  const auto sphere = make_sphere();
  Sample_options o;
  o.count = 3000;  // within estimate_noise()'s subset, so every point counts
  o.noise = 0.002;
  const Point_cloud c = sample_shape(*sphere, o);
  const Point_index index(c.points);
  std::vector<std::size_t> all(c.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  std::vector<double> scatter = point_scatter(index, all, Noise_estimate::large_k);
  const std::vector<double> one = point_scatter(index, {10}, Noise_estimate::large_k);
  EXPECT_EQ(one[0], scatter[10]) << "a point's scatter does not depend on which others are asked";
  std::nth_element(scatter.begin(), scatter.begin() + 1500, scatter.end());
  EXPECT_EQ(scatter[1500], estimate_noise(index).sigma) << "every point of a small cloud enters the median";
}
