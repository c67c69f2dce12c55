// Point_index against brute force, on random clouds and the assignment files.
#include <mlsurf/io.h>
#include <mlsurf/point_index.h>

#include "test_support.h"

#include <algorithm>
#include <random>

using namespace mlsurf;

namespace {

std::vector<Point> random_points(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Point> p;
  for (std::size_t i = 0; i < n; ++i) p.emplace_back(u(rng), u(rng), u(rng));
  return p;
}

void compare_with_brute_force(const std::vector<Point>& points, const std::vector<Point>& queries, double r) {
  const Point_index index(points);
  std::vector<std::size_t> found;
  for (const Point& q : queries) {
    std::vector<std::pair<double, std::size_t>> all;
    for (std::size_t i = 0; i < points.size(); ++i) all.push_back({CGAL::squared_distance(points[i], q), i});
    std::sort(all.begin(), all.end());
    // nearest: same distance as the brute-force winner (ties may pick either)
    EXPECT_DOUBLE_EQ(CGAL::squared_distance(points[index.nearest(q)], q), all[0].first);
    // k nearest, closest first
    index.k_nearest(q, 7, found);
    ASSERT_EQ(found.size(), 7u);
    for (std::size_t k = 0; k < 7; ++k) EXPECT_DOUBLE_EQ(CGAL::squared_distance(points[found[k]], q), all[k].first);
    // radius, in index order
    index.within_radius(q, r, found);
    std::vector<std::size_t> expected;
    for (const auto& [d2, i] : all)
      if (d2 < r * r) expected.push_back(i);
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(found, expected);
  }
}

}  // namespace

TEST(PointIndex, MatchesBruteForceOnRandomClouds) {
  for (unsigned seed = 1; seed <= 3; ++seed)
    compare_with_brute_force(random_points(2000, seed), random_points(100, seed + 10), 0.2);
}

TEST(PointIndex, MatchesBruteForceOnAssignmentFiles) {
  for (const char* name : {"sphere.off", "cat.off", "luigi.off", "bunny-1000.off"}) {
    MLSURF_REQUIRE_DATA(path, std::string("assignment/") + name);
    const Point_cloud cloud = read_points(path);
    const Point_index probe(cloud.points);
    const double r = 4 * mean_spacing(probe);
    std::vector<Point> queries;
    for (std::size_t i = 0; i < cloud.size(); i += cloud.size() / 50) queries.push_back(cloud.points[i] + Vector(r / 3, 0, 0));
    compare_with_brute_force(cloud.points, queries, r);
  }
}

TEST(PointIndex, FewerPointsThanK) {
  const Point_index index(random_points(3, 5));
  std::vector<std::size_t> found;
  index.k_nearest(Point(0, 0, 0), 10, found);
  EXPECT_EQ(found.size(), 3u);
}

TEST(PointIndex, ConcurrentQueriesAgreeWithSerial) {
  const std::vector<Point> points = random_points(5000, 9), queries = random_points(2000, 10);
  const Point_index index(points);
  std::vector<std::size_t> serial(queries.size()), parallel(queries.size());
  for (std::size_t i = 0; i < queries.size(); ++i) serial[i] = index.nearest(queries[i]);
#pragma omp parallel for num_threads(2)
  for (long i = 0; i < long(queries.size()); ++i) parallel[std::size_t(i)] = index.nearest(queries[std::size_t(i)]);
  EXPECT_EQ(serial, parallel);
}

TEST(PointIndex, MeanSpacingOfAGrid) {
  std::vector<Point> grid;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) grid.emplace_back(0.5 * i, 0.5 * j, 0);
  grid.push_back(grid.front());  // a duplicate does not pull the spacing to zero
  EXPECT_NEAR(mean_spacing(Point_index(grid)), 0.5, 1e-12);
}

// The brute-force mode answers exactly like the tree: it is what the viewer
// runs to show the tree's speed-up, so it must be the same function.
TEST(PointIndex, BruteForceModeAnswersLikeTheTree) {
  const std::vector<Point> points = random_points(1500, 7), queries = random_points(60, 8);
  const Point_index tree(points), scan(points, Point_index::Search::brute_force);
  EXPECT_EQ(tree.search(), Point_index::Search::kd_tree);
  EXPECT_EQ(scan.search(), Point_index::Search::brute_force);
  std::vector<std::size_t> a, b;
  for (const Point& q : queries) {
    EXPECT_DOUBLE_EQ(CGAL::squared_distance(points[tree.nearest(q)], q),
                     CGAL::squared_distance(points[scan.nearest(q)], q));
    tree.k_nearest(q, 9, a);
    scan.k_nearest(q, 9, b);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k)
      EXPECT_DOUBLE_EQ(CGAL::squared_distance(points[a[k]], q), CGAL::squared_distance(points[b[k]], q));
    tree.within_radius(q, 0.3, a);
    scan.within_radius(q, 0.3, b);
    EXPECT_EQ(a, b);
  }
  EXPECT_DOUBLE_EQ(mean_spacing(tree), mean_spacing(scan));
}
