// hilbert_order() against CGAL::hilbert_sort: the same permutation, on one
// thread and on a team's tasks, for clouds with duplicates and flat parts.
#include <mlsurf/internal/hilbert_order.h>

#include <CGAL/Spatial_sort_traits_adapter_3.h>
#include <CGAL/hilbert_sort.h>
#include <CGAL/property_map.h>
#include <gtest/gtest.h>

#include <random>

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace mlsurf;

namespace {

// Random points, a tenth of them repeated and a tenth on the plane z = 0.
std::vector<Point> cloud(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Point> points;
  for (std::size_t i = 0; i < n; ++i) {
    if (i % 10 == 3 && !points.empty()) points.push_back(points[i / 2]);
    else if (i % 10 == 7) points.emplace_back(u(rng), u(rng), 0.0);
    else points.emplace_back(u(rng), u(rng), u(rng));
  }
  return points;
}

std::vector<std::uint32_t> cgal_order(const std::vector<Point>& points) {
  using Item = std::pair<Point, std::uint32_t>;
  std::vector<Item> items;
  for (std::size_t i = 0; i < points.size(); ++i) items.emplace_back(points[i], std::uint32_t(i));
  CGAL::hilbert_sort(items.begin(), items.end(),
                     CGAL::Spatial_sort_traits_adapter_3<Epick, CGAL::First_of_pair_property_map<Item>>());
  std::vector<std::uint32_t> order;
  for (const Item& item : items) order.push_back(item.second);
  return order;
}

}  // namespace

TEST(HilbertOrder, IsCgalsOrderOnOneThread) {
  for (std::size_t n : {0, 1, 2, 3, 9, 100, 5000}) {
    const std::vector<Point> points = cloud(n, unsigned(n) + 1);
    EXPECT_EQ(internal::hilbert_order(points), cgal_order(points)) << n << " points";
  }
}

TEST(HilbertOrder, IsCgalsOrderOnATeamsTasks) {
  const std::vector<Point> points = cloud(50000, 7);
  std::vector<std::uint32_t> order;
#pragma omp parallel num_threads(2)
#pragma omp single
  order = internal::hilbert_order(points);
  EXPECT_EQ(order, cgal_order(points));
}
