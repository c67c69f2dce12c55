// Outlier removal: isolated points go, the surface stays, in its order.
#include <mlsurf/error.h>
#include <mlsurf/outliers.h>
#include <mlsurf/reconstruct.h>
#include <mlsurf/shapes.h>

#include "test_support.h"

#include <cmath>
#include <random>

using namespace mlsurf;

namespace {

// 20000 points of the unit sphere, then `count` points scattered through
// the shell 1.5 < r < 3 around it, with random normals.
Point_cloud sphere_with_scattered(std::size_t count) {
  Sample_options o;
  o.count = 20000;
  Point_cloud c = sample_shape(*make_sphere(), o);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> radius(1.5, 3);
  for (std::size_t i = 0; i < count; ++i) {
    Vector d(gauss(rng), gauss(rng), gauss(rng));
    d = d / std::sqrt(d.squared_length());
    c.points.push_back(CGAL::ORIGIN + radius(rng) * d);
    c.normals.push_back(d);
  }
  return c;
}

}  // namespace

TEST(Outliers, ScatteredPointsGoAndTheSurfaceStaysInOrder) {
  const Point_cloud original = sphere_with_scattered(200);
  EXPECT_TRUE(may_have_outliers(original));
  EXPECT_FALSE(may_have_outliers(sphere_with_scattered(0)));
  Point_cloud c = original;
  EXPECT_EQ(remove_outliers(c), 200u);
  ASSERT_EQ(c.size(), 20000u);
  ASSERT_EQ(c.normals.size(), 20000u);
  for (std::size_t i = 0; i < c.size(); ++i) {
    ASSERT_EQ(c.points[i], original.points[i]) << "the kept points keep their order";
    ASSERT_EQ(c.normals[i], original.normals[i]);
  }
}

TEST(Outliers, TheScreenSeesWhatTheFullSearchRemoves) {
  Outlier_options full;
  full.screen_samples = 0;
  for (std::size_t count : {0, 20, 200}) {
    Point_cloud screened = sphere_with_scattered(count), searched = screened;
    EXPECT_EQ(remove_outliers(screened), count);
    EXPECT_EQ(remove_outliers(searched, full), count);
  }
}

TEST(Outliers, AnUnevenSampleLosesNothing) {
  Sample_options o;
  o.count = 20000;
  Point_cloud c = sample_shape(*make_torus(), o);
  // Thin the half x > 0 to a tenth: a 10:1 density step.
  Point_cloud uneven;
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c.points[i].x() < 0 || i % 10 == 0) {
      uneven.points.push_back(c.points[i]);
      uneven.normals.push_back(c.normals[i]);
    }
  const std::size_t before = uneven.size();
  Outlier_options full;
  full.screen_samples = 0;
  EXPECT_EQ(remove_outliers(uneven, full), 0u);
  EXPECT_EQ(uneven.size(), before);
}

TEST(Outliers, ReconstructionReportsTheRemoval) {
  Reconstruction_options o;
  o.remove_outliers = true;
  o.grid.resolution = {64, 64, 64};
  const Reconstruction r = reconstruct_surface(sphere_with_scattered(50), o);
  EXPECT_EQ(r.report.removed_outliers, 50u);
  EXPECT_EQ(r.report.points, 20000u);
  EXPECT_EQ(r.report.topology.components, 1u);
  EXPECT_NE(r.report.to_json().find("\"removed_outliers\": 50"), std::string::npos);
  o.outliers.distance = 0.5;
  EXPECT_THROW(reconstruct_surface(sphere_with_scattered(5), o), Error);
}
