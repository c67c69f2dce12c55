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
  for (Point_3& p : c.points) p = Point_3(scale * p.x(), scale * p.y(), scale * p.z());
  return estimate_noise(Point_index(c.points));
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
      const double estimate = noise_of(*shape, 50000, sigma);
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
  EXPECT_LT(estimate_noise(index), 0.02 * mean_spacing(index));
}

TEST(ScaleEstimation, ScaleInvariant) {
  const auto torus = make_torus();
  const double unit = noise_of(*torus, 20000, 0.003);
  for (double scale : {1e-6, 1e6}) EXPECT_NEAR(noise_of(*torus, 20000, 0.003, scale) / scale, unit, 1e-6 * unit);
}

TEST(ScaleEstimation, PerPointNoiseOfTheChosenPoints) {
  const auto sphere = make_sphere();
  Sample_options o;
  o.count = 5000;
  const Point_cloud c = sample_shape(*sphere, o);
  const Point_index index(c.points);
  const std::vector<double> some = point_noise(index, {0, 10, 20});
  ASSERT_EQ(some.size(), 3u);
  const std::vector<double> all = point_noise(index, std::vector<std::size_t>{10});
  EXPECT_EQ(all[0], some[1]) << "a point's estimate does not depend on which others are asked";
}
