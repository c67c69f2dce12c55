// Cell_index (the sites' support queries) against brute force: random and
// degenerate clouds, queries inside and far outside, every cell size.
#include <mlsurf/internal/cell_index.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

using namespace mlsurf;
using internal::Cell_index;

namespace {

std::vector<Point> random_points(std::size_t n, unsigned seed, double scale = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-scale, scale);
  std::vector<Point> p;
  for (std::size_t i = 0; i < n; ++i) p.emplace_back(u(rng), u(rng), u(rng));
  return p;
}

// Every query's result is the brute-force ball, as indices of the index's
// own order, ascending; any_within agrees, and any_nearer at the distance of
// points of the set (ties with duplicates included); order() is a permutation.
void expect_brute_force(const std::vector<Point>& points, double cell, const std::vector<Point>& queries,
                        double r) {
  for (bool scan : {false, true}) {
    const Cell_index index(points, cell, scan);
    ASSERT_EQ(index.size(), points.size());
    std::vector<std::uint32_t> order = index.order();
    for (std::size_t i = 0; i < order.size(); ++i) EXPECT_EQ(index.point(i), points[order[i]]);
    std::sort(order.begin(), order.end());
    for (std::size_t i = 0; i < order.size(); ++i) ASSERT_EQ(order[i], i);
    std::vector<std::size_t> found;
    for (const Point& q : queries) {
      std::vector<std::size_t> expected;
      for (std::size_t i = 0; i < index.size(); ++i)
        if (CGAL::squared_distance(index.point(i), q) < r * r) expected.push_back(i);
      index.within_radius(q, r, found);
      EXPECT_EQ(found, expected) << "cell " << cell << " scan " << scan;
      EXPECT_EQ(index.any_within(q, r), !expected.empty());
      // any_nearer compares squares: a point exactly that far is not nearer.
      for (std::size_t i = 0; i < index.size(); i += 97) {
        const double d2 = CGAL::squared_distance(index.point(i), q);
        bool nearer = false;
        for (std::size_t j = 0; j < index.size() && !nearer; ++j) nearer = CGAL::squared_distance(index.point(j), q) < d2;
        EXPECT_EQ(index.any_nearer(q, d2), nearer) << "cell " << cell << " scan " << scan << " point " << i;
      }
    }
  }
}

}  // namespace

TEST(CellIndex, MatchesBruteForceAtEveryCellSize) {
  const auto points = random_points(3000, 1);
  auto queries = random_points(200, 2, 1.3);  // some outside the points' box
  queries.push_back(Point(10, -10, 5));     // far outside
  for (double cell : {0.01, 0.1, 0.35, 1.0, 5.0}) expect_brute_force(points, cell, queries, 0.2);
}

TEST(CellIndex, DegenerateClouds) {
  const auto queries = random_points(100, 3, 0.6);
  std::vector<Point> planar, line, same(50, Point(0.25, 0.25, 0.25));
  for (const Point& p : random_points(1000, 4, 0.5)) planar.emplace_back(p.x(), p.y(), 0.0), line.emplace_back(p.x(), 0.0, 0.0);
  for (const auto* cloud : {&planar, &line, &same}) {
    expect_brute_force(*cloud, 0.05, queries, 0.3);
    expect_brute_force(*cloud, 0.0, queries, 0.3);  // no usable cell size: one cell
  }
}

TEST(CellIndex, ManyCellsAreCoarsened) {
  // A row table of 4000² rows for 2000 points would dwarf them; it is capped.
  const auto points = random_points(2000, 5);
  expect_brute_force(points, 0.0005, random_points(20, 6), 0.01);
}

TEST(CellIndex, SortingInPlaceGivesTheCopysIndex) {
  // The constructor that takes the points over sorts them into place by
  // following the order's cycles; it must build the very index the copying
  // one does, duplicates and a single point included.
  std::vector<Point> with_duplicates = random_points(5000, 7);
  with_duplicates.insert(with_duplicates.end(), with_duplicates.begin(), with_duplicates.begin() + 300);
  for (const std::vector<Point>& points : {with_duplicates, random_points(1, 8), std::vector<Point>()}) {
    const Cell_index copied(points, 0.1);
    std::vector<Point> given = points;
    const Cell_index sorted(std::move(given), 0.1);
    ASSERT_EQ(sorted.size(), copied.size());
    EXPECT_EQ(sorted.order(), copied.order());
    for (std::size_t i = 0; i < copied.size(); ++i) ASSERT_EQ(sorted.point(i), copied.point(i)) << i;
    std::vector<std::size_t> a, b;
    for (const Point& q : random_points(50, 9)) {
      copied.within_radius(q, 0.2, a);
      sorted.within_radius(q, 0.2, b);
      EXPECT_EQ(a, b);
    }
  }
}
