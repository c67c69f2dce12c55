// Grid_3 and make_grid: frames, resolutions, margins.
#include <mlsurf/error.h>
#include <mlsurf/grid.h>
#include <mlsurf/io.h>
#include <mlsurf/shapes.h>
#include <mlsurf/internal/statistics.h>

#include "test_support.h"

#include <cmath>

using namespace mlsurf;

namespace {

// Every point lies at least `margin` inside the grid's box.
void expect_inside(const Grid_3& grid, const std::vector<Point>& points, double margin) {
  for (const Point& p : points) {
    const auto g = grid.to_grid(p);
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(g[a] * grid.cell_size[a], margin - 1e-9);
      EXPECT_LE(g[a] * grid.cell_size[a], grid.cells[a] * grid.cell_size[a] - margin + 1e-9);
    }
  }
}

}  // namespace

TEST(Grid, AxisAlignedWithResolutionAlongLongestSide) {
  const Point_cloud cloud = sample_shape(*make_box(2, 1, 0.5), {2000, 1});
  Grid_options o;
  o.resolution = {40, 0, 0};
  const Grid_3 grid = make_grid(cloud.points, o, 0.3, 0.05);
  EXPECT_TRUE(grid.axis_aligned());
  EXPECT_NEAR(grid.cell_size[0], (4 + 0.6) / 40, 1e-12);  // longest side plus both margins
  EXPECT_EQ(grid.cell_size[0], grid.cell_size[1]);
  EXPECT_EQ(grid.cells[0], 42);  // plus one padding cell each side
  expect_inside(grid, cloud.points, 0.3);
  EXPECT_EQ(grid.node(2, 3, 4), grid.origin + Vector(2 * grid.cell_size[0], 3 * grid.cell_size[1], 4 * grid.cell_size[2]));
}

TEST(Grid, PerAxisAndCellSize) {
  const Point_cloud cloud = sample_shape(*make_sphere(), {1000, 2});
  Grid_options o;
  o.resolution = Grid_options::parse_resolution("10,20,30");
  Grid_3 grid = make_grid(cloud.points, o, 0.1, 0.05);
  EXPECT_EQ(grid.cells[0], 12);
  EXPECT_EQ(grid.cells[2], 32);
  EXPECT_GT(grid.cell_size[0], grid.cell_size[2]);
  o = Grid_options();
  o.cell_size = 0.25;
  grid = make_grid(cloud.points, o, 0.1, 0.05);
  EXPECT_DOUBLE_EQ(grid.cell_size[1], 0.25);
  expect_inside(grid, cloud.points, 0.1);
}

TEST(Grid, PcaFrameIsRightHandedAndTight) {
  // A long thin box, rotated: the PCA frame follows it.
  const Point_cloud box = sample_shape(*make_box(3, 1, 0.3), {3000, 3});
  const double c = std::cos(0.6), s = std::sin(0.6);
  std::vector<Point> rotated;
  for (const Point& p : box.points) rotated.emplace_back(c * p.x() - s * p.y(), s * p.x() + c * p.y(), p.z());
  Grid_options o;
  o.alignment = Grid_options::Alignment::pca;
  o.resolution = {64, 0, 0};
  const Grid_3 grid = make_grid(rotated, o, 0.1, 0.05);
  EXPECT_NEAR(CGAL::cross_product(grid.axes[0], grid.axes[1]) * grid.axes[2], 1.0, 1e-12);
  EXPECT_NEAR(std::abs(grid.axes[0] * Vector(c, s, 0)), 1.0, 1e-3);
  expect_inside(grid, rotated, 0.1);
  Grid_options axis = o;
  axis.alignment = Grid_options::Alignment::axis;
  EXPECT_LT(grid.node_count(), make_grid(rotated, axis, 0.1, 0.05).node_count());
}

TEST(Grid, LuigiPcaFrame) {
  MLSURF_REQUIRE_DATA(path, "assignment/luigi.off");
  const Point_cloud cloud = read_points(path);
  Grid_options o;
  o.alignment = Grid_options::Alignment::pca;
  const Grid_3 grid = make_grid(cloud.points, o, 5.0, 1.9);
  EXPECT_NEAR(CGAL::cross_product(grid.axes[0], grid.axes[1]) * grid.axes[2], 1.0, 1e-12);
  expect_inside(grid, cloud.points, 5.0);
}

TEST(Grid, DefaultResolutionFollowsTheSpacing) {
  const Point_cloud cloud = sample_shape(*make_sphere(), {1000, 4});
  const Grid_3 fine = make_grid(cloud.points, {}, 0.1, 0.02);   // 2.2/0.02 = 110 cells
  EXPECT_NEAR(fine.cells[0], 112, 1);
  const Grid_3 coarse = make_grid(cloud.points, {}, 0.1, 1.0);  // clamped to 64
  EXPECT_EQ(coarse.cells[0], 66);
}

TEST(Grid, ReachCropsToTheDataOnTheSameLattice) {
  // Cropped a reach beyond the data: the same cells on the same lattice,
  // fewer of them; the outermost cells lie wholly beyond the reach, and the
  // box ends within the reach and two cells of the data.
  const Point_cloud cloud = sample_shape(*make_box(2, 1, 0.5), {2000, 5});
  Grid_options o;
  o.resolution = {40, 0, 0};
  const double margin = 0.3, reach = 0.04;
  const Grid_3 full = make_grid(cloud.points, o, margin, 0.05), cropped = make_grid(cloud.points, o, margin, 0.05, reach);
  std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const Point& p : cloud.points) {
    const auto g = cropped.to_grid(p);
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], g[a]), hi[a] = std::max(hi[a], g[a]);
  }
  const auto shift = full.to_grid(cropped.origin);
  for (int a = 0; a < 3; ++a) {
    const double cell = cropped.cell_size[a];
    EXPECT_EQ(cell, full.cell_size[a]);
    EXPECT_NEAR(shift[a], std::round(shift[a]), 1e-9);
    EXPECT_LT(cropped.cells[a], full.cells[a]);
    EXPECT_GE(lo[a] * cell, reach + cell - 1e-9);
    EXPECT_LE(lo[a] * cell, reach + 2 * cell + 1e-9);
    EXPECT_GE((cropped.cells[a] - hi[a]) * cell, reach + cell - 1e-9);
    EXPECT_LE((cropped.cells[a] - hi[a]) * cell, reach + 2 * cell + 1e-9);
  }
  // A reach as wide as the margin crops nothing.
  const Grid_3 same = make_grid(cloud.points, o, margin, 0.05, margin);
  EXPECT_EQ(same.cells, full.cells);
  EXPECT_EQ(same.origin, full.origin);
}

TEST(Grid, BadOptions) {
  EXPECT_THROW(Grid_options::parse_resolution("0"), Error);
  EXPECT_THROW(Grid_options::parse_resolution("10,20"), Error);
  EXPECT_THROW(Grid_options::parse_resolution("ten"), Error);
  EXPECT_THROW(Grid_options::parse_alignment("diagonal"), Error);
  Grid_options o;
  o.resolution = {100000, 0, 0};
  EXPECT_THROW(o.validate(), Error);
  o = Grid_options();
  o.cell_size = 1e-9;
  EXPECT_THROW(make_grid(sample_shape(*make_sphere(), {100, 1}).points, o, 0.1, 0.1), Error);
}
