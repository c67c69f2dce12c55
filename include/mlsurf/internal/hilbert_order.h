// The order of a point set along a Hilbert curve, sorted on several threads.
#pragma once
#include <mlsurf/types.h>

#include <cstdint>
#include <vector>

namespace mlsurf::internal {

/// \brief The indices of `points` along a Hilbert curve: exactly the order
/// CGAL::hilbert_sort (median policy, its fixed-seed shuffle first) gives
/// the (point, index) pairs, whatever the thread count.
///
/// CGAL runs its median recursion on several threads only with TBB, which
/// mlsurf does not use; here the first level (seven median splits into the
/// eight octants of the curve) runs as OpenMP tasks, and each octant is then
/// sorted by CGAL's own recursion as a task of its own. Called inside a
/// parallel region's single construct, the tasks join that team (the shape
/// statistics run beside them); outside one, they run in order.
/// 1M points: 0.31 s on one thread.
std::vector<std::uint32_t> hilbert_order(const std::vector<Point>& points);

}  // namespace mlsurf::internal
