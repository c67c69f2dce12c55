// The far field F of an Mls_implicit_function_3: blended tangent planes of
// the nearest input points, where the fit has too little support.
#include "mls_state.h"

#include <algorithm>
#include <cmath>

namespace mlsurf {

namespace {

using internal::Candidate_sites;
using internal::Support_sites;

// F from the `count` input points nearest to x, nearest first (point(q)
// and normal(q) the q-th): the k-th's and farther weigh nothing.
template <class Point_at, class Normal_at>
double blend_planes(const Point& x, std::size_t count, Point_at point, Normal_at normal,
                           Vector* gradient) {
  const double outer2 = CGAL::squared_distance(x, point(count - 1));
  double sum = 0, weight = 0;
  Vector blend = CGAL::NULL_VECTOR;
  for (std::size_t q = 0; q + 1 < count; ++q) {
    const Point p = point(q);
    const Vector n = normal(q);
    const double t = outer2 > 0 ? 1 - CGAL::squared_distance(x, p) / outer2 : 0, w = t * t;
    sum += w * ((x - p) * n);
    blend = blend + w * n;
    weight += w;
  }
  if (!(weight > 0)) {  // k + 1 equidistant points: take the nearest plane
    if (gradient) *gradient = normal(0);
    return (x - point(0)) * normal(0);
  }
  if (gradient) *gradient = blend / weight;
  return sum / weight;
}

}  // namespace

// The far field: the tangent-plane distances of the k nearest input
// points, blended with weights (1 − d²/d²_{k+1})² that vanish as a point
// leaves the k nearest, so F is continuous. One nearest plane alone (the
// textbook choice) jumps at every Voronoi boundary and has the wrong sign
// beside sharp edges, where the nearest sample may lie on the other face.
// The gradient returned is the blend of the normals (the weights' own
// derivative is left out; documented).
double Mls_implicit_function_3::State::far_field(const Point& x, Vector* gradient) const {
  thread_local std::vector<std::size_t> nn;
  input.k_nearest(x, far_field_neighbours + 1, nn);
  return blend_planes(
      x, nn.size(), [&](std::size_t q) { return input.point(nn[q]); }, [&](std::size_t q) { return normals[nn[q]]; },
      gradient);
}

// F at x from the sites in support when the k + 1 input points nearest to
// x are among them: the same F as the kd-tree's (ties in distance aside)
// without its search, which was a fifth of the evaluation on hound.off,
// where the prior is on at three evaluations in four. Every input point
// nearer than the smallest support is a site in support of x, so the
// k + 1 nearest found there are the nearest overall when the last of them
// is nearer than that.
//
// Only sites nearer than the smallest support count, and nearer still
// than the (k+1)-th of the thread's previous such search plus the step
// from it (the nodes of a cluster come in space order): the k + 1 nearest
// lie within that, so most sites are skipped without an insertion. A hint
// that turns out too tight (fewer than k + 1 found) is searched again
// without it, so the result never depends on it.
double Mls_implicit_function_3::State::far_field(const Point& x, const Candidate_sites& candidates, const Support_sites& nb,
                 Vector* gradient) const {
  constexpr std::size_t k = far_field_neighbours;
  thread_local Point last_x;
  thread_local double last_reach = -1;  // ‖p − last_x‖ of the last search's (k+1)-th, or < 0
  double best[k + 1];     // ‖c − x‖² of the nearest input points in support, ascending
  std::size_t at[k + 1];  // and their positions in nb
  const double all = smallest_support * smallest_support;
  double below = all;
  if (last_reach >= 0) {
    const double reach = (last_reach + std::sqrt(CGAL::squared_distance(x, last_x))) * (1 + 1e-9);
    below = std::min(all, reach * reach);
  }
  std::size_t found = 0;
  if (zero_sites_are_points) {
    found = internal::nearest_sites(nb, !point_sites(), k + 1, at, best, below);
    if (found < k + 1 && below < all) found = internal::nearest_sites(nb, !point_sites(), k + 1, at, best, all);
  }
  last_reach = found == k + 1 ? std::sqrt(best[k]) : -1;
  last_x = x;
  if (found < k + 1) return far_field(x, gradient);
  auto site = [&](std::size_t q) { return std::size_t(nb.candidate[at[q]]); };
  return blend_planes(
      x, k + 1, [&](std::size_t q) { return Point(candidates.x[site(q)], candidates.y[site(q)], candidates.z[site(q)]); },
      [&](std::size_t q) { return Vector(candidates.nx[site(q)], candidates.ny[site(q)], candidates.nz[site(q)]); },
      gradient);
}

}  // namespace mlsurf
