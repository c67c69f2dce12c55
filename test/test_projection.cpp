// The MLS projection: it takes noisy samples of analytic shapes to their
// surface, leaves clean ones where they are, is idempotent and independent
// of the thread count, and resamples at the spacing asked for.
#include <mlsurf/error.h>
#include <mlsurf/point_index.h>
#include <mlsurf/projection.h>
#include <mlsurf/shapes.h>

#include "test_support.h"

#include <cmath>

using namespace mlsurf;

namespace {

double diagonal(const Analytic_shape& shape) {
  const CGAL::Bbox_3 b = shape.bbox();
  return std::sqrt(CGAL::square(b.xmax() - b.xmin()) + CGAL::square(b.ymax() - b.ymin()) +
                   CGAL::square(b.zmax() - b.zmin()));
}

double mean_distance(const Analytic_shape& shape, const std::vector<Point>& points) {
  double sum = 0;
  for (const Point& p : points) sum += std::abs(shape.signed_distance(p));
  return sum / double(points.size());
}

Point_cloud noisy_sample(const Analytic_shape& shape, std::size_t count, double noise) {
  Sample_options o;
  o.count = count;
  o.seed = 3;
  o.noise = noise;
  return sample_shape(shape, o);
}

// A support of `times` × the sample's noise σ (σ = `noise` × diagonal).
Projection_options with_radius(const Analytic_shape& shape, double noise, double times, const char* method) {
  Projection_options o;
  o.set_method(method);
  o.radius = {Relative_length::Unit::absolute, times * noise * diagonal(shape)};
  o.radius_given = true;
  o.function.radius = o.radius;
  o.function.noise_radius = 0;
  return o;
}

}  // namespace

// σ = 0.5% of the diagonal is more than a spacing here. The support rule
// (8σ here) suits detailed shapes; these smooth ones gain from a wider
// support, which the risk estimate finds (2× the rule, 16σ), and APSS, which
// also reads the exact normals, at 10σ.
TEST(Projection, NoisySamplesOfSphereAndTorusMoveOntoTheSurface) {
  for (const char* name : {"sphere", "torus"}) {
    const auto shape = make_shape(name);
    const Point_cloud cloud = noisy_sample(*shape, 20000, 0.005);
    const double before = mean_distance(*shape, cloud.points);
    const double by_default = mean_distance(*shape, smooth_point_set(cloud).cloud.points);
    EXPECT_LT(by_default, before / 5) << name;
    const double apss = mean_distance(*shape, smooth_point_set(cloud, with_radius(*shape, 0.005, 10, "apss")).cloud.points);
    EXPECT_LT(apss, before / 5) << name;
  }
}

// The support Levin's projection keeps on noise is the trial whose smoothed
// points lie nearest the true surface (in mean squared distance, within 5%
// of the nearest trial's), on a smooth sphere and torus, where it widens,
// and on a box, whose edges stop it.
TEST(Projection, TheRiskEstimateKeepsTheSupportNearestTheTrueSurface) {
  for (const char* name : {"sphere", "torus", "box"}) {
    const auto shape = make_shape(name);
    for (double noise : {0.0025, 0.005}) {
      const Point_cloud cloud = noisy_sample(*shape, 10000, noise);
      const Mls_projection projection(cloud);
      const std::vector<Support_trial>& trials = projection.support_trials();
      ASSERT_GE(trials.size(), 2u) << name << " " << noise;
      double kept = 0, nearest = HUGE_VAL;
      for (const Support_trial& trial : trials) {
        Projection_options o;
        o.radius = {Relative_length::Unit::absolute, trial.radius};
        o.radius_given = true;
        double squared = 0;
        for (const Point& p : smooth_point_set(cloud, o).cloud.points) squared += CGAL::square(shape->signed_distance(p));
        nearest = std::min(nearest, squared);
        if (trial.radius == projection.radius()) kept = squared;
      }
      EXPECT_GT(kept, 0) << name << " " << noise << ": the kept support is one of the trials";
      EXPECT_LE(kept, 1.05 * nearest) << name << " " << noise;
    }
  }
  // An exact sample takes the rule's support, with no trials.
  const Point_cloud clean = noisy_sample(*make_shape("sphere"), 10000, 0);
  EXPECT_TRUE(Mls_projection(clean).support_trials().empty());
}

TEST(Projection, ACleanSampleStaysWhereItIs) {
  for (const char* name : {"sphere", "torus"}) {
    const auto shape = make_shape(name);
    const Point_cloud cloud = noisy_sample(*shape, 20000, 0);
    const Point_cloud smoothed = smooth_point_set(cloud).cloud;
    double worst = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i)
      worst = std::max(worst, std::sqrt((smoothed.points[i] - cloud.points[i]).squared_length()));
    EXPECT_LT(worst, 1e-6 * diagonal(*shape)) << name;
    // The normals stay the surface's, on the input's side.
    for (std::size_t i = 0; i < cloud.size(); ++i) ASSERT_GT(smoothed.normals[i] * cloud.normals[i], 0.999) << name;
  }
}

TEST(Projection, AProjectedPointProjectsOntoItself) {
  for (const char* name : {"sphere", "torus"}) {
    const auto shape = make_shape(name);
    const Point_cloud cloud = noisy_sample(*shape, 10000, 0.005);
    for (const char* method : {"levin", "pss", "apss"}) {
      Projection_options o;
      o.set_method(method);
      // Adamson and Alexa's step converges linearly, and slowly where the
      // weighted normals turn fast (the torus's inner rim): give it room.
      if (o.method == Projection_options::Method::pss) o.max_iterations = 200;
      const Mls_projection projection(cloud, o);
      std::vector<Point> once;
      for (const Projected_point& p : projection.project(cloud.points)) once.push_back(p.point);
      const std::vector<Projected_point> twice = projection.project(once);
      double worst = 0;
      for (std::size_t i = 0; i < once.size(); ++i)
        worst = std::max(worst, std::sqrt((twice[i].point - once[i]).squared_length()));
      EXPECT_LT(worst, 1e-6 * projection.radius()) << name << " " << method;
    }
  }
}

TEST(Projection, TheSameAtEveryThreadCount) {
  const auto shape = make_torus();
  const Point_cloud cloud = noisy_sample(*shape, 5000, 0.002);
  Projection_options one, two;
  one.threads = 1;
  two.threads = 2;
  const Point_cloud a = smooth_point_set(cloud, one).cloud, b = smooth_point_set(cloud, two).cloud;
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.points[i], b.points[i]);
    ASSERT_EQ(a.normals[i], b.normals[i]);
  }
}

TEST(Projection, LevinNeedsNoNormalsAndOrientsItsOwnConsistently) {
  const auto shape = make_sphere();
  Point_cloud cloud = noisy_sample(*shape, 5000, 0.001);
  cloud.normals.clear();
  const Point_cloud smoothed = smooth_point_set(cloud).cloud;
  ASSERT_EQ(smoothed.normals.size(), cloud.size());
  std::size_t outward = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) outward += smoothed.normals[i] * (smoothed.points[i] - CGAL::ORIGIN) > 0;
  // One side for all: the orientation is a spanning tree's, outward or not.
  EXPECT_TRUE(outward == 0 || outward == cloud.size()) << outward << " of " << cloud.size();
  Projection_options pss;
  pss.set_method("pss");
  EXPECT_THROW(smooth_point_set(cloud, pss), Error);
  EXPECT_THROW(pss.set_method("bogus"), Error);
}

TEST(Projection, ResamplingKeepsTheSpacingWithoutHolesOrClusters) {
  const auto shape = make_sphere();
  const Point_cloud cloud = noisy_sample(*shape, 20000, 0);
  for (double spacing : {0.01, 0.02, 0.05}) {  // finer and coarser than the input's 0.0125
    const Resampling r = resample_point_set(cloud, {spacing, 0});
    const Spacing_statistics s = spacing_statistics(Point_index(r.cloud.points));
    EXPECT_NEAR(s.mean, spacing, 0.2 * spacing);
    EXPECT_LT(s.largest, 2 * spacing);
    EXPECT_GT(s.smallest, 0.8 * spacing);
    EXPECT_LT(mean_distance(*shape, r.cloud.points), 1e-6);
    for (std::size_t i = 0; i < r.cloud.size(); ++i)
      ASSERT_GT(r.cloud.normals[i] * (r.cloud.points[i] - CGAL::ORIGIN), 0.999);
  }
  const Resampling four = resample_point_set(cloud, {0, 4 * cloud.size()});
  EXPECT_NEAR(double(four.cloud.size()), 4.0 * double(cloud.size()), 0.15 * 4.0 * double(cloud.size()));
  EXPECT_THROW(resample_point_set(cloud, {-1, 0}), Error);
  EXPECT_THROW(resample_point_set(cloud, {0, 0}), Error);
}
