// mlsurf internal: orientation_confidence() at every stride-th point only.
#pragma once
#include <mlsurf/types.h>

#include <cstddef>
#include <vector>

namespace mlsurf::internal {

/// orientation_confidence() of points 0, stride, 2 stride, ... (the field
/// is still the whole cloud's): a share of doubtful points read on a large
/// cloud at a fraction of the cost. The same \throws.
std::vector<double> orientation_confidence(const std::vector<Point>& points, const std::vector<Vector>& normals,
                                           std::size_t stride);

}  // namespace mlsurf::internal
