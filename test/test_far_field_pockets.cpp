// Far-field pockets: sign changes out of the sites' reach are turned, the
// surface near the sites is left alone.
#include <mlsurf/internal/far_field_pockets.h>

#include "test_support.h"

#include <algorithm>
#include <cmath>

using namespace mlsurf;
using mlsurf::test::cube_grid;

namespace {

double length(const Point& x) { return std::sqrt((x - CGAL::ORIGIN).squared_length()); }

// A sphere of radius 0.5 whose sites reach 0.2 from it, with a spurious
// negative blob of radius `blob` centred 0.85 from the origin, out of reach.
double sphere_and_blob(const Point& x, double blob) {
  return std::min(length(x) - 0.5, std::sqrt(CGAL::squared_distance(x, Point(0.85, 0, 0))) - blob);
}

Grid_values sphere_with_blob(double blob) {
  Grid_values values(cube_grid(1.2, 48));
  values.allocate_all();
  const Grid_3& grid = values.grid();
  for (int k = 0; k <= 48; ++k)
    for (int j = 0; j <= 48; ++j)
      for (int i = 0; i <= 48; ++i) values.set(i, j, k, float(sphere_and_blob(grid.node(i, j, k), blob)));
  return values;
}

bool out_of_reach(const Point& x) { return std::abs(length(x) - 0.5) >= 0.2; }

}  // namespace

TEST(FarFieldPockets, ABlobOutOfReachIsTurnedAndTheSurfaceKept) {
  Grid_values values = sphere_with_blob(0.1);
  const Grid_values before = values;
  const Far_field_pockets report = remove_far_field_pockets(values, out_of_reach);
  EXPECT_EQ(report.pockets, 1u);
  EXPECT_GT(report.nodes, 0u);
  EXPECT_EQ(report.unresolved, 0u);
  const Grid_3& grid = values.grid();
  for (int k = 0; k <= 48; ++k)
    for (int j = 0; j <= 48; ++j)
      for (int i = 0; i <= 48; ++i) {
        float v, w;
        values.value(i, j, k, v), before.value(i, j, k, w);
        const Point x = grid.node(i, j, k);
        if (!out_of_reach(x)) EXPECT_EQ(v, w) << "changed near the sites";
        else EXPECT_EQ(v < 0, length(x) < 0.5) << "a sign out of reach is not the sphere's";
      }
}

TEST(FarFieldPockets, SameResultWithOneAndTwoThreadsAndNothingToDoOnACleanField) {
  Grid_values one = sphere_with_blob(0.1), two = sphere_with_blob(0.1);
  remove_far_field_pockets(one, out_of_reach, 1 << 16, 1);
  remove_far_field_pockets(two, out_of_reach, 1 << 16, 2);
  for (std::size_t s = 0; s < one.brick_count(); ++s)
    for (int q = 0; q < Grid_values::brick_nodes; ++q)
      EXPECT_TRUE(one.brick_values(s)[q] == two.brick_values(s)[q] ||
                  (std::isnan(one.brick_values(s)[q]) && std::isnan(two.brick_values(s)[q])));
  Grid_values clean = sphere_with_blob(0);  // a blob of radius 0 changes no sign
  EXPECT_EQ(remove_far_field_pockets(clean, out_of_reach).pockets, 0u);
}

TEST(FarFieldPockets, APocketLargerThanTheCapIsLeft) {
  Grid_values values = sphere_with_blob(0.1);
  const Far_field_pockets report = remove_far_field_pockets(values, out_of_reach, 5);
  EXPECT_EQ(report.pockets, 0u);
  EXPECT_GT(report.unresolved, 0u);
}

TEST(FarFieldPockets, KeptBricksAreLeftAlone) {
  // The blob's bricks kept (as the hole front's are): its crossings close a
  // hole, not a pocket, and nothing changes.
  Grid_values values = sphere_with_blob(0.1);
  const Grid_values before = values;
  const Grid_3& grid = values.grid();
  std::vector<std::uint64_t> kept;
  for (int k = 0; k <= 48; ++k)  // the bricks of the nodes within a cell of the blob
    for (int j = 0; j <= 48; ++j)
      for (int i = 0; i <= 48; ++i)
        if (CGAL::squared_distance(grid.node(i, j, k), Point(0.85, 0, 0)) < 0.15 * 0.15)
          kept.push_back(Grid_values::brick_key(i / Grid_values::brick, j / Grid_values::brick, k / Grid_values::brick));
  ASSERT_FALSE(kept.empty());
  std::sort(kept.begin(), kept.end());
  kept.erase(std::unique(kept.begin(), kept.end()), kept.end());
  const Far_field_pockets report = remove_far_field_pockets(values, out_of_reach, 1 << 16, 0, {}, kept);
  EXPECT_EQ(report.pockets, 0u);
  for (std::size_t s = 0; s < values.brick_count(); ++s)
    for (int q = 0; q < Grid_values::brick_nodes; ++q)
      ASSERT_TRUE(values.brick_values(s)[q] == before.brick_values(s)[q] ||
                  (std::isnan(values.brick_values(s)[q]) && std::isnan(before.brick_values(s)[q])));
}

TEST(FarFieldPockets, BordersWithinReachGetExactEnds) {
  // A blob of radius 0.2 reaches 0.05 into the sites' reach: its part beyond
  // is turned, its part within stays, and the border between them becomes a
  // sign change. With every magnitude scrambled (as the octree leaves the
  // nodes it interpolates), the evaluator gives both ends of each such edge
  // their exact values, the turned end negated, as on the exact grid.
  const auto evaluate = [](const Point* xs, std::size_t n, double* out) {
    for (std::size_t i = 0; i < n; ++i) out[i] = sphere_and_blob(xs[i], 0.2);
  };
  Grid_values exact = sphere_with_blob(0.2), scrambled = exact;
  const Grid_3& grid = exact.grid();
  for (int k = 0; k <= 48; ++k)
    for (int j = 0; j <= 48; ++j)
      for (int i = 0; i <= 48; ++i) {
        float v;
        scrambled.value(i, j, k, v);
        scrambled.set(i, j, k, v * float(1 + 0.5 * std::sin(7 * i + 3 * j + k)));  // same sign
      }
  EXPECT_EQ(remove_far_field_pockets(exact, out_of_reach, 1 << 16, 0, evaluate).pockets, 1u);
  EXPECT_EQ(remove_far_field_pockets(scrambled, out_of_reach, 1 << 16, 0, evaluate).pockets, 1u);
  std::size_t borders = 0;
  for (int k = 0; k < 48; ++k)
    for (int j = 0; j < 48; ++j)
      for (int i = 0; i < 48; ++i)
        for (int a = 0; a < 3; ++a) {
          const int m[3] = {i + (a == 0), j + (a == 1), k + (a == 2)};
          float v, w, sv, sw;
          exact.value(i, j, k, v), exact.value(m[0], m[1], m[2], w);
          scrambled.value(i, j, k, sv), scrambled.value(m[0], m[1], m[2], sw);
          ASSERT_EQ(v < 0, sv < 0);
          if ((v < 0) == (w < 0) || out_of_reach(grid.node(i, j, k)) == out_of_reach(grid.node(m[0], m[1], m[2])))
            continue;
          ++borders;
          EXPECT_EQ(sv, v);
          EXPECT_EQ(sw, w);
        }
  EXPECT_GT(borders, 0u);
}
