#include <mlsurf/internal/hilbert_order.h>

#include <CGAL/Hilbert_sort_median_3.h>
#include <CGAL/Spatial_sort_traits_adapter_3.h>
#include <CGAL/hilbert_sort.h>
#include <CGAL/property_map.h>
#include <boost/random/linear_congruential.hpp>
#include <boost/random/random_number_generator.hpp>

#include <utility>

namespace mlsurf::internal {

namespace {

// Pairs, not indices into `points`: each comparison reads its own element
// instead of chasing an index (1M points: 0.37 -> 0.31 s).
using Item = std::pair<Point, std::uint32_t>;
using Iterator = std::vector<Item>::iterator;
using Traits = CGAL::Spatial_sort_traits_adapter_3<Epick, CGAL::First_of_pair_property_map<Item>>;
using Sorter = CGAL::Hilbert_sort_median_3<Traits, CGAL::Sequential_tag>;
template <int axis, bool up>
using Less = CGAL::internal::Hilbert_cmp_3<Traits, axis, up>;

template <int axis, bool up>
Iterator split(Iterator begin, Iterator end) {
  return CGAL::internal::hilbert_split(begin, end, Less<axis, up>(Traits()));
}

}  // namespace

std::vector<std::uint32_t> hilbert_order(const std::vector<Point>& points) {
  std::vector<Item> items(points.size());
  for (std::size_t i = 0; i < items.size(); ++i) items[i] = {points[i], std::uint32_t(i)};
  // As CGAL::hilbert_sort does, to keep its order: a shuffle from a fixed seed.
  boost::rand48 random;
  boost::random_number_generator<boost::rand48, std::ptrdiff_t> rng(random);
  CGAL::cpp98::random_shuffle(items.begin(), items.end(), rng);
  const Sorter sorter{Traits()};
  // Sorter::recursive_sort<0, false, false, false>'s first level (x, then y,
  // then z medians), its eight recursive calls as tasks.
  Iterator m[9];
  m[0] = items.begin(), m[8] = items.end();
  if (items.size() > 1) {
    m[4] = split<0, false>(m[0], m[8]);
#pragma omp task default(shared)
    {
      m[2] = split<1, false>(m[0], m[4]);
#pragma omp task default(shared)
      m[1] = split<2, false>(m[0], m[2]);
      m[3] = split<2, true>(m[2], m[4]);
#pragma omp taskwait
    }
    m[6] = split<1, true>(m[4], m[8]);
    m[5] = split<2, false>(m[4], m[6]);
    m[7] = split<2, true>(m[6], m[8]);
#pragma omp taskwait
#pragma omp task default(shared)
    sorter.recursive_sort<2, false, false, false>(m[0], m[1]);
#pragma omp task default(shared)
    sorter.recursive_sort<1, false, false, false>(m[1], m[2]);
#pragma omp task default(shared)
    sorter.recursive_sort<1, false, false, false>(m[2], m[3]);
#pragma omp task default(shared)
    sorter.recursive_sort<0, false, true, true>(m[3], m[4]);
#pragma omp task default(shared)
    sorter.recursive_sort<0, false, true, true>(m[4], m[5]);
#pragma omp task default(shared)
    sorter.recursive_sort<1, true, false, true>(m[5], m[6]);
#pragma omp task default(shared)
    sorter.recursive_sort<1, true, false, true>(m[6], m[7]);
    sorter.recursive_sort<2, true, true, false>(m[7], m[8]);
#pragma omp taskwait
  }
  std::vector<std::uint32_t> order(items.size());
  for (std::size_t q = 0; q < order.size(); ++q) order[q] = items[q].second;
  return order;
}

}  // namespace mlsurf::internal
