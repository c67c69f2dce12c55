// Where a wider fit blends into the grid around small handles: the weight
// is one in the windows, none beyond the ramp, smooth between, with the
// gradient it claims; the blend changes only the bricks it lists, and
// the swap puts it in and takes it out again.
#include <mlsurf/internal/handle_refit.h>

#include <gtest/gtest.h>

#include "test_support.h"

#include <cmath>

using namespace mlsurf;
using internal::Handle_refit;
using internal::Small_handles;

namespace {

// A small torus 0.4 across at (10, 0, 0): windows of 1 (blocks of 0.5) hold it.
const Small_handles& small_torus_handles() {
  static const Small_handles handles(mlsurf::test::torus_mesh(24, 12, 0.15, 0.05, Vector(10, 0, 0)), 0.5);
  return handles;
}

}  // namespace

TEST(HandleRefit, WeightIsOneInTheWindowsAndFallsSmoothlyToNoneAtTheRamp) {
  const Small_handles& handles = small_torus_handles();
  ASSERT_FALSE(handles.empty());
  const double ramp = 0.2;
  const Handle_refit region(handles, ramp);
  ASSERT_FALSE(region.empty());
  EXPECT_EQ(region.weight(Point(10, 0, 0)), 1) << "the torus lies in a window";
  EXPECT_EQ(region.weight(Point(0, 0, 0)), 0) << "far away";
  // Along +x from the torus: the windows' extent is where the weight leaves 1.
  double last = 1, edge = 0;
  for (double x = 10; x < 12; x += 0.001) {
    const double t = region.weight(Point(x, 0, 0));
    EXPECT_LE(t, last + 1e-12) << x;
    if (t < 1 && edge == 0) edge = x;
    last = t;
  }
  ASSERT_GT(edge, 10.2) << "the window reaches past the torus";
  EXPECT_NEAR(region.weight(Point(edge + ramp / 2, 0, 0)), 0.5, 0.01) << "a smoothstep: half at half the ramp";
  EXPECT_EQ(region.weight(Point(edge + ramp + 0.002, 0, 0)), 0);
  // The gradient against central differences, in the ramp, off the axes.
  for (const Point& x : {Point(edge + 0.05, 0.03, -0.02), Point(edge + 0.12, 0.1, 0.05), Point(edge + 0.17, 0, 0)}) {
    Vector g;
    const double t = region.weight(x, &g);
    ASSERT_GT(t, 0);
    ASSERT_LT(t, 1);
    const double h = 1e-6;
    for (int a = 0; a < 3; ++a) {
      Vector d(a == 0 ? h : 0, a == 1 ? h : 0, a == 2 ? h : 0);
      const double numeric = (region.weight(x + d) - region.weight(x - d)) / (2 * h);
      EXPECT_NEAR(g[a], numeric, 1e-5 * std::max(1.0, std::abs(numeric))) << x << " axis " << a;
    }
  }
}

TEST(HandleRefit, BlendTakesTheRefitByWeightInTheBricksItListsAndNowhereElse) {
  const Small_handles& handles = small_torus_handles();
  const Handle_refit region(handles, 0.2);
  // A grid of cells of 0.05 from (8, −2, −2): bricks of 0.4.
  Grid_3 grid;
  grid.origin = Point(8, -2, -2);
  grid.cell_size = {0.05, 0.05, 0.05};
  grid.cells = {80, 80, 80};
  Grid_values first(grid), refit(grid);
  std::vector<std::uint64_t> all;
  const auto counts = first.brick_counts();
  for (int i = 0; i < counts[0]; ++i)
    for (int j = 0; j < counts[1]; ++j)
      for (int k = 0; k < counts[2]; ++k) all.push_back(Grid_values::brick_key(i, j, k));
  // The last brick along x a uniform one: a sign beyond the band, never refitted.
  std::vector<std::uint64_t> evaluated;
  std::vector<std::pair<std::uint64_t, float>> uniform;
  for (std::uint64_t key : all)
    if (Grid_values::decode(key)[0] == counts[0] - 1) uniform.push_back({key, 1.0f}); else evaluated.push_back(key);
  first.allocate(evaluated, uniform);
  refit.allocate(evaluated);
  for (std::size_t s = 0; s < first.brick_count(); ++s)
    if (!first.is_uniform(s)) std::fill(first.brick_values(s), first.brick_values(s) + Grid_values::brick_nodes, 2.0f);
  for (std::size_t s = 0; s < refit.brick_count(); ++s)
    std::fill(refit.brick_values(s), refit.brick_values(s) + Grid_values::brick_nodes, -6.0f);

  const std::vector<std::uint64_t> keys = region.bricks(first);
  ASSERT_FALSE(keys.empty());
  EXPECT_LT(keys.size(), evaluated.size() / 4) << "the windows cover a corner of the grid";
  for (std::uint64_t key : keys) EXPECT_NE(Grid_values::decode(key)[0], counts[0] - 1) << "no uniform brick";
  region.blend(first, refit, keys, 2);
  // The blend goes into a copy of the first grid; what it replaced comes out.
  Grid_values blended = first;
  Handle_refit::swap(blended, refit, keys);
  std::size_t inside = 0, ramp = 0;
  for (int i = 0; i <= grid.cells[0]; ++i)
    for (int j = 0; j <= grid.cells[1]; ++j)
      for (int k = 0; k <= grid.cells[2]; ++k) {
        float before, after;
        ASSERT_TRUE(first.value(i, j, k, before));
        ASSERT_TRUE(blended.value(i, j, k, after));
        const auto b = std::array<int, 3>{i / Grid_values::brick, j / Grid_values::brick, k / Grid_values::brick};
        const bool listed = std::binary_search(keys.begin(), keys.end(), Grid_values::brick_key(b[0], b[1], b[2]));
        const double t = region.weight(grid.node(i, j, k));
        if (!listed) {
          EXPECT_EQ(after, before) << i << " " << j << " " << k;
          EXPECT_EQ(t, 0) << "a brick the weight reaches is listed";
          continue;
        }
        EXPECT_FLOAT_EQ(after, float((1 - t) * 2.0 + t * -6.0)) << i << " " << j << " " << k;
        float saved;
        ASSERT_TRUE(refit.value(i, j, k, saved));
        EXPECT_EQ(saved, before) << "the swap hands back what the blend replaced";
        inside += t == 1, ramp += t > 0 && t < 1;
      }
  EXPECT_GT(inside, 0u);
  EXPECT_GT(ramp, 0u);
  // Swapped back, the grid is the first fit's again, bit for bit.
  Handle_refit::swap(blended, refit, keys);
  for (std::size_t s = 0; s < first.brick_count(); ++s) {
    const auto c = first.brick_coordinates(s);
    const float* a = static_cast<const Grid_values&>(first).brick_values(s);
    const Grid_values& back = blended;  // read uniform bricks too
    const float* b = back.brick_values(std::size_t(back.slot(c[0], c[1], c[2])));
    EXPECT_TRUE(std::equal(a, a + Grid_values::brick_nodes, b));
  }
}

TEST(HandleRefit, TheBlendsGradientIsTheBlendedFunctionsGradient) {
  // f = x and f′ = y² + z: (1 − t)·f + t·f′ against central differences,
  // in a window, in the ramp and beyond.
  const Small_handles& handles = small_torus_handles();
  const Handle_refit region(handles, 0.2);
  auto f = [](const Point& p, Vector* g) { if (g) *g = Vector(1, 0, 0); return p.x(); };
  auto f_refit = [](const Point& p, Vector* g) { if (g) *g = Vector(0, 2 * p.y(), 1); return p.y() * p.y() + p.z(); };
  auto blended = [&](const Point& p, Vector* g) {
    Vector g0, g1;
    const double a = f(p, &g0), b = f_refit(p, &g1);
    return region.blend(p, a, b, g0, g1, g);
  };
  double edge = 10;
  while (region.weight(Point(edge, 0, 0)) == 1) edge += 0.001;
  int in_ramp = 0;
  for (const Point& x : {Point(10, 0.01, 0), Point(edge + 0.03, 0.02, -0.01), Point(edge + 0.1, -0.05, 0.04),
                         Point(edge + 0.15, 0, 0.1), Point(edge + 0.5, 0, 0)}) {
    Vector g;
    const double value = blended(x, &g);
    const double t = region.weight(x);
    in_ramp += t > 0 && t < 1;
    EXPECT_NEAR(value, (1 - t) * f(x, nullptr) + t * f_refit(x, nullptr), 1e-12);
    const double h = 1e-6;
    for (int a = 0; a < 3; ++a) {
      const Vector d(a == 0 ? h : 0, a == 1 ? h : 0, a == 2 ? h : 0);
      EXPECT_NEAR(g[a], (blended(x + d, nullptr) - blended(x - d, nullptr)) / (2 * h), 1e-5) << x << " axis " << a;
    }
  }
  EXPECT_EQ(in_ramp, 3);
}
