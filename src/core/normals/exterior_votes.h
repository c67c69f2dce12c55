// Which side of the surface each normal faces, where a voxelisation can tell.
#pragma once
#include <mlsurf/types.h>

#include <vector>

namespace mlsurf::internal {

/// \brief Votes from a voxelisation of the points (cells of two mean
/// spacings, dilated once so sampling gaps close) whose exterior is
/// flood-filled from the grid's boundary: +1 when the first free cell along
/// +n is exterior and the first along −n inside (an enclosed region of at
/// least a tenth of the largest), −1 for the reverse, 0 where the test
/// cannot tell (thin parts, where both sides are exterior; open scans, where
/// the flood leaks in; small pockets; walks that leave the point's own shell).
std::vector<signed char> exterior_votes(const std::vector<Point>& points, const std::vector<Vector>& normals,
                                        double spacing);

}  // namespace mlsurf::internal
