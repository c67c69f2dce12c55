// Far-field pockets: sign changes out of the sites' reach are turned, the
// surface near the sites is left alone.
#include <mlsurf/far_field_pockets.h>

#include "test_support.h"

#include <cmath>

using namespace mlsurf;
using mlsurf::test::cube_grid;

namespace {

double length(const Point_3& x) { return std::sqrt((x - CGAL::ORIGIN).squared_length()); }

// A sphere of radius 0.5 whose sites reach 0.2 from it, with a spurious
// negative blob of radius `blob` centred 0.85 from the origin, out of reach.
Grid_values sphere_with_blob(double blob) {
  Grid_values values(cube_grid(1.2, 48));
  values.allocate_all();
  const Grid_3& grid = values.grid();
  const Point_3 centre(0.85, 0, 0);
  for (int k = 0; k <= 48; ++k)
    for (int j = 0; j <= 48; ++j)
      for (int i = 0; i <= 48; ++i) {
        const Point_3 x = grid.node(i, j, k);
        values.set(i, j, k, float(std::min(length(x) - 0.5, std::sqrt(CGAL::squared_distance(x, centre)) - blob)));
      }
  return values;
}

bool out_of_reach(const Point_3& x) { return std::abs(length(x) - 0.5) >= 0.2; }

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
        const Point_3 x = grid.node(i, j, k);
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
