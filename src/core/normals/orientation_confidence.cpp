// How firmly each normal agrees with the winding number of the whole cloud.
#include <mlsurf/error.h>
#include <mlsurf/internal/orientation_confidence.h>
#include <mlsurf/internal/winding_number.h>
#include <mlsurf/normals.h>
#include <mlsurf/point_index.h>

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace mlsurf {

namespace internal {

std::vector<double> orientation_confidence(const std::vector<Point>& points, const std::vector<Vector>& normals,
                                           std::size_t stride) {
  if (normals.size() != points.size())
    throw Error(std::to_string(points.size()) + " points but " + std::to_string(normals.size()) +
                " normals to rate; give one per point");
  const std::size_t k = internal::Winding_number::area_neighbours;
  if (points.size() <= k)
    throw Error("orientation confidence needs more than " + std::to_string(k) + " points, got " +
                std::to_string(points.size()));
  std::vector<Vector> unit(normals.size());
  for (std::size_t i = 0; i < normals.size(); ++i) {
    const double length = std::sqrt(normals[i].squared_length());
    if (!(length > 0) || !std::isfinite(length))
      throw Error("orientation confidence needs a nonzero, finite normal at every point (point " +
                  std::to_string(i) + ")");
    unit[i] = normals[i] / length;
  }
  const Neighbour_distances distances = neighbour_distances(Point_index(points), k);
  // Half a spacing: outside the point's own softened kernel, and short of
  // the far sheet of most thin parts.
  const double delta = 0.5 * mean_spacing(distances);
  const internal::Winding_number winding(points, unit, distances.kth);
  stride = std::max<std::size_t>(stride, 1);
  const std::size_t rated = (points.size() + stride - 1) / stride;
  std::vector<Point> probes(2 * rated);
  for (std::size_t r = 0; r < rated; ++r) {
    const std::size_t i = r * stride;
    probes[2 * r] = points[i] - delta * unit[i];
    probes[2 * r + 1] = points[i] + delta * unit[i];
  }
  std::vector<double> w(probes.size());
  constexpr std::size_t chunk = 128;  // a batch of probes traverses the tree together
  const std::ptrdiff_t chunks = std::ptrdiff_t((probes.size() + chunk - 1) / chunk);
#pragma omp parallel for schedule(dynamic, 4)
  for (std::ptrdiff_t c = 0; c < chunks; ++c) {
    const std::size_t begin = std::size_t(c) * chunk;
    winding.evaluate(&probes[begin], std::min(chunk, probes.size() - begin), &w[begin], nullptr);
  }
  std::vector<double> confidence(rated);
  for (std::size_t r = 0; r < rated; ++r) confidence[r] = w[2 * r] - w[2 * r + 1];
  return confidence;
}

}  // namespace internal

std::vector<double> orientation_confidence(const std::vector<Point>& points, const std::vector<Vector>& normals) {
  return internal::orientation_confidence(points, normals, 1);
}

}  // namespace mlsurf
