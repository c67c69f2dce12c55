// The neighbour searches that normal estimation's fits and tree share.
#pragma once
#include <mlsurf/internal/hilbert_order.h>
#include <mlsurf/point_index.h>
#include <mlsurf/types.h>

#include <cstdint>
#include <vector>

namespace mlsurf::internal {

/// A cloud's kd-tree and Hilbert order, made once for every pass over it
/// (on 1M points 0.57 s and 0.29 s). Searches made along the order read the
/// same parts of the tree one after another.
struct Cloud_searches {
  explicit Cloud_searches(const std::vector<Point>& points) : index(points), order(hilbert_order(points)) {}
  const std::vector<Point>& points() const { return index.points(); }

  Point_index index;
  std::vector<std::uint32_t> order;
};

}  // namespace mlsurf::internal
