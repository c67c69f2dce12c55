// The constraint set: 3N constraints, ε shrunk until p_i owns its offsets.
#include <mlsurf/constraints.h>
#include <mlsurf/error.h>
#include <mlsurf/io.h>
#include <mlsurf/shapes.h>

#include "test_support.h"

#include <limits>

using namespace mlsurf;

namespace {

void expect_offsets_owned(const Point_cloud& cloud, const Constraint_set& set) {
  const Point_index index(cloud.points);
  for (std::size_t j = 0; j < set.size(); ++j) {
    if (set.kinds[j] == Constraint_set::Kind::surface) continue;
    const std::size_t i = set.sources[j];
    const double own = CGAL::squared_distance(set.positions[j], cloud.points[i]);
    const double nearest = CGAL::squared_distance(set.positions[j], cloud.points[index.nearest(set.positions[j])]);
    EXPECT_LE(own, nearest) << "constraint " << j;
    const double expected = set.kinds[j] == Constraint_set::Kind::outside ? set.epsilons[i] : -set.epsilons[i];
    EXPECT_DOUBLE_EQ(set.values[j], expected);
  }
}

}  // namespace

TEST(Constraints, ThreePerPointAndOffsetsOwned) {
  const Point_cloud cloud = sample_shape(*make_torus(), {3000, 4});
  const Point_index index(cloud.points);
  const Constraint_set set = build_constraints(cloud, index, 0.1);
  EXPECT_EQ(set.size(), 3 * cloud.size());
  EXPECT_EQ(set.dropped_offsets, 0u);
  expect_offsets_owned(cloud, set);
  for (double e : set.epsilons) EXPECT_LE(e, 0.1);
}

TEST(Constraints, DuplicatesTerminate) {
  Point_cloud cloud = sample_shape(*make_sphere(), {200, 2});
  cloud.points.push_back(cloud.points[0]);  // an exact duplicate
  cloud.normals.push_back(cloud.normals[0]);
  cloud.points.push_back(cloud.points[1]);  // a duplicate with the opposite normal
  cloud.normals.push_back(-cloud.normals[1]);
  const Constraint_set set = build_constraints(cloud, Point_index(cloud.points), 0.5, 20);
  expect_offsets_owned(cloud, set);
  EXPECT_EQ(set.size() + 2 * set.dropped_offsets, 3 * cloud.size());
}

TEST(Constraints, AssignmentSphere) {
  MLSURF_REQUIRE_DATA(path, "assignment/sphere.off");
  const Point_cloud cloud = read_points(path);
  const Constraint_set set = build_constraints(cloud, Point_index(cloud.points), 0.01 * 3.46);
  EXPECT_EQ(set.size(), 3 * 642u);
  expect_offsets_owned(cloud, set);
}

TEST(Constraints, WrittenAsColouredPly) {
  const Point_cloud cloud = sample_shape(*make_sphere(), {100, 3});
  const Constraint_set set = build_constraints(cloud, Point_index(cloud.points), 0.05);
  const std::string path = test::temp_dir() + "/constraints.ply";
  write_constraints(path, set);
  EXPECT_EQ(read_points(path).size(), set.size());
}

TEST(Constraints, EpsilonMustBePositive) {
  const Point_cloud cloud = sample_shape(*make_sphere(), {100, 5});
  const Point_index index(cloud.points);
  for (double epsilon : {0.0, -0.1, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()})
    EXPECT_THROW(build_constraints(cloud, index, epsilon), Error) << epsilon;
}
