#include <mlsurf/internal/sorted_points.h>

#include <mlsurf/internal/hilbert_order.h>

#include <exception>

namespace mlsurf::internal {

namespace {

// hilbert_order() on the whole team: its tasks need a parallel region.
std::vector<std::uint32_t> sorted_order(const std::vector<Point>& points) {
  std::vector<std::uint32_t> order;
  std::exception_ptr failure;  // an exception may not leave an OpenMP block
#pragma omp parallel
#pragma omp single
  try {
    order = hilbert_order(points);
  } catch (...) {
    failure = std::current_exception();
  }
  if (failure) std::rethrow_exception(failure);
  return order;
}

}  // namespace

Sorted_points::Sorted_points(const std::vector<Point>& points, Point_index::Search search)
    : order(sorted_order(points)), index(in_order(points, order), search) {}

bool Sorted_points::sorts(const std::vector<Point>& points, Point_index::Search search) const {
  if (points.size() != order.size() || index.search() != search) return false;
  for (std::size_t q = 0; q < order.size(); ++q)
    if (!(index.point(q) == points[order[q]])) return false;
  return true;
}

}  // namespace mlsurf::internal
