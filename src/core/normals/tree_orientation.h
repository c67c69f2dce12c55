// Orientation along a spanning tree of the neighbour graph.
#pragma once
#include <mlsurf/types.h>

#include "cloud_searches.h"

#include <cstddef>
#include <vector>

namespace mlsurf::internal {

/// \brief Orients `normals` by Prim's algorithm on the symmetric k-neighbour
/// graph with a tangent-plane-aware cost, grown from the points whose side
/// exterior_votes() tells and from one extreme point of each component. An
/// edge between two sheets that face each other across a gap or a thin slab
/// gives opposite normals. Returns the number of components of the graph.
std::size_t orient_along_tree(const Cloud_searches& searches, std::vector<Vector>& normals, int k);

}  // namespace mlsurf::internal
