// The hole cap of an Mls_implicit_function_3: f cut off by the winding
// number across holes in the sample, and inside the solid's pockets.
#include "mls_state.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mlsurf {

namespace {

using internal::Support_sites;

}  // namespace

// The distance from x to the nearest input point, and x minus that point
// into `offset`, when the sites in support tell: a site of value 0 is an
// input point (see zero_sites_are_points), and every input point nearer
// than the smallest support is among the sites in support, so the nearest
// zero site there, if nearer than that, is the nearest point. Otherwise
// false, and the distance is at least the smallest support.
bool Mls_implicit_function_3::State::nearest_point_in_support(const Support_sites& nb, double& d, Vector& offset) const {
  if (!zero_sites_are_points) return false;
  double best = std::numeric_limits<double>::infinity();
  std::size_t at = 0;
  internal::nearest_sites(nb, !point_sites(), 1, &at, &best);
  d = std::sqrt(best);
  if (!(d < smallest_support)) return false;
  offset = -support * Vector(nb.u[0][at], nb.u[1][at], nb.u[2][at]);
  return true;
}
// The same from the kd-tree, anywhere.
double Mls_implicit_function_3::State::nearest_point(const Point& x, Vector& offset) const {
  offset = x - input.point(input.nearest(x));
  return std::sqrt(offset.squared_length());
}
bool Mls_implicit_function_3::State::cap_query(const Point& x, double f, const Support_sites& nb, Cap_query& q) const {
  if (!(f < 0) && !(fill_pockets && f > 0)) return false;
  q.f = f;
  q.x = x;
  q.exact = nearest_point_in_support(nb, q.d, q.offset);
  if (!q.exact) q.d = zero_sites_are_points ? smallest_support * (1 - 1e-9) : 0;  // a hair below: rounding
  const double h = f > 0 ? -f : f;
  if (!q.exact && !(q.d - hole_margin > h)) q.d = nearest_point(x, q.offset), q.exact = true;
  return q.d - hole_margin > h;  // else within δ of the data: g = f
}
double Mls_implicit_function_3::State::cap(const Cap_query& query, double w, const Vector& grad_w, Vector* gradient) const {
  const bool fill = query.f > 0;  // the mirror image: work on −f and −g
  const double h = fill ? -query.f : query.f;
  const double outside = fill ? 1 - w : w;  // the winding number of the other side
  // min(d − δ, cap_solid) ≤ cap_solid, so a bound of it over every distance
  // from the lower bound on that keeps g = f is enough.
  if (!query.exact && cap_solid_bound(query.d, outside, fill) <= h) return query.f;
  Cap_query q = query;
  if (!q.exact) q.d = nearest_point(q.x, q.offset);
  const double d = q.d;
  double level_derivative = 0;
  const double level = hole_level_at(d, fill, &level_derivative);
  // of h's sign where outside > τ(d); d·τ(d)/τ₀ at outside = 0
  const double solid = d * (level - outside) / hole_level;
  const double capped = std::min(d - hole_margin, solid);
  if (capped <= h) return q.f;
  if (gradient) {
    const Vector unit = d > 0 ? q.offset / d : CGAL::NULL_VECTOR;
    const Vector grad_outside = fill ? -grad_w : grad_w;
    // ∇(d(τ(d) − o)/τ₀) = ((τ − o + d·τ′)∇d − d∇o)/τ₀
    const double along = (level - outside + d * level_derivative) / hole_level;
    const Vector g = d - hole_margin <= solid ? unit : along * unit - (d / hole_level) * grad_outside;
    *gradient = fill ? -g : g;
  }
  return fill ? -capped : capped;
}
double Mls_implicit_function_3::State::capped(const Point& x, double f, const Support_sites& nb, Vector* gradient) const {
  Cap_query q;
  if (!cap_query(x, f, nb, q)) return f;
  Vector grad_w;
  const double w = (*winding)(x, gradient ? &grad_w : nullptr);
  return cap(q, w, grad_w, gradient);
}

}  // namespace mlsurf
