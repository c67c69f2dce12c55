// The narrow band: which bricks are evaluated, and the signs of the rest.
#include <mlsurf/internal/narrow_band.h>
#include <mlsurf/shapes.h>

#include <mlsurf/internal/threads.h>
#include "test_support.h"

#include <algorithm>
#include <cmath>

using namespace mlsurf;
using mlsurf::test::cube_grid;

namespace {

Point brick_centre(const Grid_3& grid, std::uint64_t key) {
  const auto b = Grid_values::decode(key);
  const int h = Grid_values::brick / 2;
  return grid.node(b[0] * Grid_values::brick + h, b[1] * Grid_values::brick + h, b[2] * Grid_values::brick + h);
}

}  // namespace

TEST(NarrowBand, SolidSphereInsideIsNegative) {
  const Grid_3 grid = cube_grid(1.5, 96);
  const Point_cloud cloud = sample_shape(*make_sphere(1.0), {20000, 61});
  const auto sdf = [](const Point& x) { return std::sqrt((x - CGAL::ORIGIN).squared_length()) - 1.0; };
  const Narrow_band band = build_narrow_band(grid, cloud.points, 0.1, sdf);
  ASSERT_FALSE(band.shell.empty());
  std::size_t inside = 0;
  for (std::size_t q = 0; q < band.shell.size(); ++q) {
    const double d = sdf(brick_centre(grid, band.shell[q]));
    EXPECT_EQ(band.shell_sign[q] > 0, d > 0) << "shell brick at distance " << d;
    inside += d < 0;
  }
  EXPECT_GT(inside, 0u);
  // Band and shell are disjoint, and every band brick is near the data.
  for (std::uint64_t key : band.shell) EXPECT_FALSE(std::binary_search(band.band.begin(), band.band.end(), key));
  for (std::uint64_t key : band.band) EXPECT_LT(std::abs(sdf(brick_centre(grid, key))), 0.1 + 1.5 * 8 * 3.0 / 96);
}

TEST(NarrowBand, HollowCavityIsOutside) {
  // A shell between radii 0.5 and 1: the cavity inside is outside the solid,
  // and its far field says so; the enclosed region must follow the vote.
  const Grid_3 grid = cube_grid(1.5, 192);
  Point_cloud cloud = sample_shape(*make_sphere(1.0), {20000, 62});
  const Point_cloud inner = sample_shape(*make_sphere(0.5), {8000, 63});
  cloud.points.insert(cloud.points.end(), inner.points.begin(), inner.points.end());
  const auto sdf = [](const Point& x) {
    const double r = std::sqrt((x - CGAL::ORIGIN).squared_length());
    return std::max(r - 1.0, 0.5 - r);
  };
  const Narrow_band band = build_narrow_band(grid, cloud.points, 0.08, sdf);
  std::size_t cavity = 0;
  for (std::size_t q = 0; q < band.shell.size(); ++q) {
    const Point c = brick_centre(grid, band.shell[q]);
    if (std::sqrt((c - CGAL::ORIGIN).squared_length()) < 0.42) {
      ++cavity;
      EXPECT_GT(band.shell_sign[q], 0);
    }
  }
  EXPECT_GT(cavity, 0u);
}

TEST(NarrowBand, HoleWiderThanTheBandKeepsTheInsideEnclosed) {
  // A unit sphere with its cap z > 0.6 unsampled: the opening (radius 0.8)
  // is far wider than the band, so the region outside the band reaches in
  // through it, and the inside's shell would be "outside". With the solid's
  // test the bricks on both sides of its surface across the hole join the
  // band, and the inside is an enclosed region again.
  const Grid_3 grid = cube_grid(1.5, 96);
  const Point_cloud all = sample_shape(*make_sphere(1.0), {20000, 65});
  std::vector<Point> open;
  for (const Point& p : all.points)
    if (p.z() <= 0.6) open.push_back(p);
  const auto sdf = [](const Point& x) { return std::sqrt((x - CGAL::ORIGIN).squared_length()) - 1.0; };
  const Solid_test in_ball = [&](const std::vector<Point>& xs, std::vector<char>& inside) {
    inside.resize(xs.size());
    for (std::size_t q = 0; q < xs.size(); ++q) inside[q] = sdf(xs[q]) < 0;
  };
  auto deep_inside_signs = [&](const Narrow_band& band) {  // of the shell bricks well inside the ball
    std::vector<int> signs;
    for (std::size_t q = 0; q < band.shell.size(); ++q)
      if (sdf(brick_centre(grid, band.shell[q])) < -0.3) signs.push_back(band.shell_sign[q]);
    return signs;
  };
  const Narrow_band leaky = build_narrow_band(grid, open, 0.1, sdf);
  EXPECT_TRUE(leaky.hole_front.empty());
  const std::vector<int> leaked = deep_inside_signs(leaky);
  ASSERT_FALSE(leaked.empty());
  EXPECT_TRUE(std::all_of(leaked.begin(), leaked.end(), [](int s) { return s > 0; }));

  const Narrow_band band = build_narrow_band(grid, open, 0.1, sdf, in_ball);
  ASSERT_FALSE(band.hole_front.empty());
  const double brick = Grid_values::brick * grid.cell_size[0];
  for (std::uint64_t key : band.hole_front) {
    EXPECT_TRUE(std::binary_search(band.band.begin(), band.band.end(), key));
    const Point c = brick_centre(grid, key);
    EXPECT_LT(std::abs(sdf(c)), brick) << "a front brick far from the solid's surface, at " << c;
    EXPECT_GT(c.z(), 0.6 - brick) << "a front brick away from the hole, at " << c;
  }
  const std::vector<int> enclosed = deep_inside_signs(band);
  ASSERT_FALSE(enclosed.empty());
  EXPECT_TRUE(std::all_of(enclosed.begin(), enclosed.end(), [](int s) { return s < 0; }));
  for (std::size_t q = 0; q < band.shell.size(); ++q)
    if (sdf(brick_centre(grid, band.shell[q])) > brick) EXPECT_GT(band.shell_sign[q], 0);
}

// The flags and the votes run in parallel; the band, the shell and its signs
// may not depend on the team.
TEST(NarrowBand, SameAtAnyThreadCount) {
  const Grid_3 grid = cube_grid(1.5, 128);
  const Point_cloud cloud = sample_shape(*make_torus(), {30000, 64});
  const auto sdf = [](const Point& x) {
    const double ring = std::sqrt(x.x() * x.x() + x.y() * x.y()) - 1.0;
    return std::sqrt(ring * ring + x.z() * x.z()) - 0.4;
  };
  Narrow_band first;
  for (int threads : {1, 2, 3}) {
    const Scoped_team_size team(threads);
    const Narrow_band band = build_narrow_band(grid, cloud.points, 0.06, sdf);
    ASSERT_FALSE(band.shell.empty());
    if (threads == 1) {
      first = band;
      continue;
    }
    EXPECT_EQ(band.band, first.band) << threads << " threads";
    EXPECT_EQ(band.shell, first.shell) << threads << " threads";
    EXPECT_EQ(band.shell_sign, first.shell_sign) << threads << " threads";
  }
}
