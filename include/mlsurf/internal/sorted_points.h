// A cloud's points in Hilbert order with their kd-tree, made once for the
// clean stage's screens and the fit.
#pragma once
#include <mlsurf/point_index.h>

#include <cstdint>
#include <vector>

namespace mlsurf::internal {

/// `values` in the given order: entry q is values[order[q]]; none where
/// there are none (a cloud without normals).
template <class T>
std::vector<T> in_order(const std::vector<T>& values, const std::vector<std::uint32_t>& order) {
  std::vector<T> out;
  if (values.empty()) return out;
  out.reserve(order.size());
  for (std::uint32_t i : order) out.push_back(values[i]);
  return out;
}

/// \brief The points of a cloud in Hilbert order (hilbert_order()) and a
/// Point_index over them in that order: what Mls_implicit_function_3 works
/// on. reconstruct_surface()'s clean stage makes them for its screens and
/// hands them to the fit, which then sorts and indexes nothing again (the
/// kd-tree of a 1M-point cloud takes 0.4 s to build).
struct Sorted_points {
  std::vector<std::uint32_t> order;  ///< sorted position -> the cloud's index
  Point_index index;                 ///< the points in that order

  explicit Sorted_points(const std::vector<Point>& points, Point_index::Search search = Point_index::Search::kd_tree);
  /// Whether these are `points`, sorted, searched by `search`.
  bool sorts(const std::vector<Point>& points, Point_index::Search search) const;
};

}  // namespace mlsurf::internal
