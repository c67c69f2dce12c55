// The constraint offsets' ε of a range of points, as build_constraints()
// shrinks them, and a constraint site's position: shared by the whole
// build and by the fit's parts, so that both make the same sites bit for bit.
#pragma once
#include <mlsurf/point_index.h>
#include <mlsurf/types.h>

#include <cstddef>
#include <vector>

namespace mlsurf::internal {

/// ε_i of the points [begin, end) of `index`: halved from `epsilon` until
/// p_i is the nearest input point to both p_i ± ε_i·n_i; 0 (no offsets)
/// past `max_halvings`. In parallel; the same at any team size.
std::vector<double> offset_epsilons(const Point_index& index, const std::vector<Vector>& normals, double epsilon,
                                    int max_halvings, std::size_t begin, std::size_t end);

/// The offset site of p on the side `e` gives: p + e·n (e = ±ε).
inline Point offset_site(const Point& p, double e, const Vector& n) { return p + e * n; }

}  // namespace mlsurf::internal
