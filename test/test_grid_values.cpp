// Brick evaluation: what the octree's proofs may interpolate, and what not.
#include <mlsurf/error.h>
#include <mlsurf/internal/grid_values.h>

#include "test_support.h"

#include <atomic>
#include <cmath>
#include <limits>

using namespace mlsurf;
using mlsurf::test::cube_grid;

namespace {

// f = slope · (|x| − 0.7): a sphere whose |∇f| is `slope`.
double steep_sphere(const Point& x, double slope) {
  return slope * (std::sqrt((x - CGAL::ORIGIN).squared_length()) - 0.7);
}

}  // namespace

TEST(GridValues, EdgesThatChangeSignHaveExactEnds) {
  // The proofs assume |∇f| ≤ L; here |∇f| = 6 and L = 1, so some nodes are
  // interpolated beside a sign change. Those must be found and evaluated:
  // marching cubes may only ever cut an edge between two exact values.
  const Grid_3 grid = cube_grid(1.0, 48);
  const double slope = 6;
  Grid_values values(grid);
  values.allocate_all();
  std::atomic<std::size_t> calls{0};
  const Cluster_evaluator evaluate = [&](const Point* xs, std::size_t n, double* out) {
    calls += n;
    for (std::size_t i = 0; i < n; ++i) out[i] = steep_sphere(xs[i], slope);
  };
  const std::size_t evaluated = evaluate_bricks(values, {}, evaluate, 1.0, 2);
  EXPECT_EQ(evaluated, calls.load());
  const std::size_t nodes = std::size_t(grid.cells[0] + 1) * (grid.cells[1] + 1) * (grid.cells[2] + 1);
  EXPECT_LT(evaluated, nodes / 2);  // the octree did interpolate
  std::size_t cut_edges = 0;
  for (int k = 0; k <= grid.cells[2]; ++k)
    for (int j = 0; j <= grid.cells[1]; ++j)
      for (int i = 0; i <= grid.cells[0]; ++i) {
        float v;
        ASSERT_TRUE(values.value(i, j, k, v));
        for (int a = 0; a < 3; ++a) {
          int n[3] = {i, j, k};
          if (++n[a] > grid.cells[a]) continue;
          float w;
          ASSERT_TRUE(values.value(n[0], n[1], n[2], w));
          if ((v < 0) == (w < 0)) continue;
          ++cut_edges;
          EXPECT_EQ(v, float(steep_sphere(grid.node(i, j, k), slope))) << i << " " << j << " " << k;
          EXPECT_EQ(w, float(steep_sphere(grid.node(n[0], n[1], n[2]), slope))) << n[0] << " " << n[1] << " " << n[2];
        }
      }
  EXPECT_GT(cut_edges, 1000u);
}

TEST(GridValues, SameValuesWithOneAndTwoThreads) {
  const Grid_3 grid = cube_grid(1.0, 40);
  const Cluster_evaluator evaluate = [](const Point* xs, std::size_t n, double* out) {
    for (std::size_t i = 0; i < n; ++i) out[i] = steep_sphere(xs[i], 3);
  };
  Grid_values one(grid), two(grid);
  one.allocate_all(), two.allocate_all();
  evaluate_bricks(one, {}, evaluate, 2.0, 1);
  evaluate_bricks(two, {}, evaluate, 2.0, 2);
  for (std::size_t s = 0; s < one.brick_count(); ++s)
    for (int q = 0; q < Grid_values::brick_nodes; ++q) {
      const float a = one.brick_values(s)[q], b = two.brick_values(s)[q];
      EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << s << " " << q;
    }
}

TEST(GridValues, RaisedBoundaryCutsAnInsideFlatAndMidway) {
  // A half-space f = z − 0.5 on [−1, 1]³: its inside reaches the faces
  // x, y = ±1 and z = −1. raise_boundary makes every face node positive
  // (and a NaN, a node never evaluated, the value given);
  // inside nodes there become −f, so each cut lies midway between the face
  // and the next node, whatever f is there (it was at the raised value's
  // mercy: a node of f = −0.01 cut at a hundredth of the cell).
  const Grid_3 grid = cube_grid(1.0, 16);
  Grid_values values(grid);
  values.allocate_all();
  for (int k = 0; k <= 16; ++k)
    for (int j = 0; j <= 16; ++j)
      for (int i = 0; i <= 16; ++i) values.set(i, j, k, float(grid.node(i, j, k).z() - 0.5));
  values.set(16, 3, 13, std::numeric_limits<float>::quiet_NaN());  // where f would be 0.125
  values.raise_boundary(0.25f);
  float never = 0;
  ASSERT_TRUE(values.value(16, 3, 13, never));
  EXPECT_EQ(never, 0.25f);
  values.set(16, 3, 13, float(grid.node(16, 3, 13).z() - 0.5));
  for (int k = 0; k <= 16; ++k)
    for (int j = 0; j <= 16; ++j)
      for (int i = 0; i <= 16; ++i) {
        const bool face = i == 0 || j == 0 || k == 0 || i == 16 || j == 16 || k == 16;
        const double f = grid.node(i, j, k).z() - 0.5;
        float v;
        ASSERT_TRUE(values.value(i, j, k, v));
        if (!face || f > 0) EXPECT_EQ(v, float(f));  // an outside node keeps its value: the box may lie near the surface
        else EXPECT_EQ(v, std::max(float(-f), std::numeric_limits<float>::min()));
      }
}

TEST(GridValues, UniformBricksReadAsTheirValueAndGetStorageOnlyWhenChanged) {
  // A 24-cell grid of 4³ bricks: two dense bricks, three uniform ones (two
  // sharing a value, one of them on the grid's boundary and negative).
  const Grid_3 grid = cube_grid(1.0, 24);
  Grid_values values(grid);
  const std::uint64_t dense[2] = {Grid_values::brick_key(1, 1, 1), Grid_values::brick_key(2, 1, 1)};
  const std::vector<std::pair<std::uint64_t, float>> uniform = {
      {Grid_values::brick_key(1, 2, 1), 0.5f}, {Grid_values::brick_key(0, 1, 1), -0.5f},
      {Grid_values::brick_key(1, 1, 2), 0.5f}};
  values.allocate({dense[0], dense[1]}, uniform);
  ASSERT_EQ(values.brick_count(), 5u);
  EXPECT_EQ(values.memory_bytes(), Grid_values::memory_bytes(2, 3));
  EXPECT_LT(Grid_values::memory_bytes(2, 3), Grid_values::memory_bytes(3));  // a uniform brick holds no values
  float v = 0;
  ASSERT_TRUE(values.value(8, 16, 8, v));  // brick (1, 2, 1)
  EXPECT_EQ(v, 0.5f);
  ASSERT_TRUE(values.value(15, 23, 15, v));
  EXPECT_EQ(v, 0.5f);
  ASSERT_TRUE(values.value(9, 9, 9, v));  // a dense brick starts at NaN
  EXPECT_TRUE(std::isnan(v));

  // set() gives its brick values of its own: the other brick of that value keeps it.
  values.set(8, 16, 8, -1.0f);
  ASSERT_TRUE(values.value(8, 16, 8, v));
  EXPECT_EQ(v, -1.0f);
  ASSERT_TRUE(values.value(8, 17, 8, v));
  EXPECT_EQ(v, 0.5f);
  ASSERT_TRUE(values.value(8, 8, 16, v));  // brick (1, 1, 2)
  EXPECT_EQ(v, 0.5f);
  EXPECT_FALSE(values.is_uniform(std::size_t(values.slot(1, 2, 1))));
  EXPECT_TRUE(values.is_uniform(std::size_t(values.slot(1, 1, 2))));
  EXPECT_EQ(values.memory_bytes(), Grid_values::memory_bytes(3, 2));

  // The negative uniform brick on the face x = 0 is mirrored there only.
  values.raise_boundary(0.25f);
  ASSERT_TRUE(values.value(0, 9, 9, v));
  EXPECT_EQ(v, 0.5f);
  ASSERT_TRUE(values.value(1, 9, 9, v));
  EXPECT_EQ(v, -0.5f);
  // A positive uniform brick on no boundary face stays uniform.
  EXPECT_TRUE(values.is_uniform(std::size_t(values.slot(1, 1, 2))));

  EXPECT_THROW(values.allocate({dense[0]}, {{dense[0], 1.0f}}), Error);  // both dense and uniform
}
