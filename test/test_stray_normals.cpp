// Stray normals: a patch of normals that lean away from the surface together
// takes the surface's normals, on the right side; exact normals and single
// wrong ones stay as they are.
#include <mlsurf/error.h>
#include <mlsurf/internal/threads.h>
#include <mlsurf/reconstruct.h>
#include <mlsurf/shapes.h>
#include <mlsurf/stray_normals.h>

#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace mlsurf;

namespace {

const double pi = 3.14159265358979323846;

double degrees_between(const Vector& a, const Vector& b) {
  const double c = a * b / std::sqrt(a.squared_length() * b.squared_length());
  return std::acos(std::clamp(c, -1.0, 1.0)) * 180 / pi;
}

// `n` turned by `angle` degrees about the x axis.
Vector turned(const Vector& n, double angle) {
  const double c = std::cos(angle * pi / 180), s = std::sin(angle * pi / 180);
  return Vector(n.x(), c * n.y() - s * n.z(), s * n.y() + c * n.z());
}

// 20000 exact samples of the unit sphere whose normals within `cap` radians
// of the north pole are all turned by 75° (a patch of stray normals).
Point_cloud sphere_with_turned_cap(double cap, std::vector<char>& in_cap) {
  Point_cloud c = sample_shape(*make_sphere(), {20000, 3});
  in_cap.assign(c.size(), 0);
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c.points[i].z() > std::cos(cap)) in_cap[i] = 1, c.normals[i] = turned(c.normals[i], 75);
  return c;
}

}  // namespace

TEST(StrayNormals, APatchTurnedTogetherTakesTheSurfacesNormalsOnTheRightSide) {
  std::vector<char> in_cap;
  const Point_cloud original = sphere_with_turned_cap(0.3, in_cap);
  Point_cloud c = original;
  const Point_index index(c.points);
  EXPECT_TRUE(may_have_stray_normals(c, index));
  const std::size_t replaced = replace_stray_normals(c, index);
  std::size_t cap_size = 0, fixed = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Vector truth = c.points[i] - CGAL::ORIGIN;
    if (!in_cap[i]) {
      ASSERT_EQ(c.normals[i], original.normals[i]) << "a right normal outside the patch stays";
      continue;
    }
    ++cap_size;
    if (c.normals[i] == original.normals[i]) continue;
    ++fixed;
    EXPECT_LT(degrees_between(c.normals[i], truth), 5) << "the plane's normal, outwards, at point " << i;
  }
  EXPECT_EQ(replaced, fixed);
  EXPECT_GT(fixed, cap_size * 9 / 10) << "of " << cap_size << " turned normals (a few at the rim have a face of their own)";
}

TEST(StrayNormals, ExactAndSingleWrongNormalsStay) {
  // A smooth exact sample: nothing strays.
  for (const auto& shape : {make_sphere(), make_torus()}) {
    Point_cloud c = sample_shape(*shape, {20000, 5});
    const Point_index index(c.points);
    EXPECT_FALSE(may_have_stray_normals(c, index)) << shape->name();
    Stray_normal_options every_point;
    every_point.screen_samples = 0;
    EXPECT_EQ(replace_stray_normals(c, index, every_point), 0u) << shape->name();
  }
  // Single normals turned by 75° among right ones: their neighbours turn
  // away from them, so they are the fit's to average, not a stray patch.
  Point_cloud c = sample_shape(*make_sphere(), {20000, 5});
  for (std::size_t i = 0; i < c.size(); i += 500) c.normals[i] = turned(c.normals[i], 75);
  const Point_cloud original = c;
  Stray_normal_options every_point;
  every_point.screen_samples = 0;
  EXPECT_EQ(replace_stray_normals(c, every_point), 0u);
  for (std::size_t i = 0; i < c.size(); ++i) ASSERT_EQ(c.normals[i], original.normals[i]);
}

TEST(StrayNormals, TheScreenSkipsTooFewAndTheResultIsTheSameOnAnyThreadCount) {
  std::vector<char> in_cap;
  // A cap of 0.02 radians holds about 2 of 20000 points: below the
  // screen's 0.1%, so the cloud keeps its normals unless every point is tested.
  const Point_cloud tiny = sphere_with_turned_cap(0.02, in_cap);
  EXPECT_FALSE(may_have_stray_normals(tiny, Point_index(tiny.points)));

  const Point_cloud original = sphere_with_turned_cap(0.3, in_cap);
  std::vector<Vector> first;
  for (int threads : {1, 2, 3}) {
    const Scoped_team_size team(threads);
    Point_cloud c = original;
    replace_stray_normals(c);
    if (first.empty()) first = c.normals;
    for (std::size_t i = 0; i < c.size(); ++i) ASSERT_EQ(c.normals[i], first[i]) << threads << " threads, point " << i;
  }
}

TEST(StrayNormals, TheReconstructionReplacesThemFirstAndSaysHowMany) {
  std::vector<char> in_cap;
  const Point_cloud c = sphere_with_turned_cap(0.3, in_cap);
  Reconstruction_options o;
  o.grid.resolution = {48, 0, 0};
  const Reconstruction replaced = reconstruct_surface(c, o);
  EXPECT_GT(replaced.report.replaced_normals, 0u);
  EXPECT_NE(replaced.report.to_json().find("\"replaced_normals\": " + std::to_string(replaced.report.replaced_normals)),
            std::string::npos);
  o.replace_stray_normals = false;
  const Reconstruction kept = reconstruct_surface(c, o);
  EXPECT_EQ(kept.report.replaced_normals, 0u);
  const double replaced_error = test::mean_error(replaced.mesh, *make_sphere()), kept_error = test::mean_error(kept.mesh, *make_sphere());
  std::printf("mean distance to the sphere: %g with the patch replaced, %g kept\n", replaced_error, kept_error);
  EXPECT_LT(replaced_error, kept_error);
  EXPECT_THROW(
      {
        Stray_normal_options bad;
        bad.patch_angle = 0;
        Point_cloud copy = c;
        replace_stray_normals(copy, bad);
      },
      Error);
}
