#include <mlsurf/internal/zero_set_projection.h>

#include <cmath>

namespace mlsurf {

Zero_set_projection project_onto_zero_set(const Value_and_gradient& f, const Point& start, int max_steps,
                                          double tolerance, double max_move) {
  Zero_set_projection result{start, 0, false};
  Point& x = result.point;
  for (; result.steps < max_steps; ++result.steps) {
    Vector g;
    const double value = f(x, &g);
    const double g2 = g.squared_length();
    if (std::abs(value) < tolerance) {
      result.converged = true;
      break;
    }
    if (!(g2 > 0)) break;
    Point candidate = x - (value / g2) * g;
    const Vector moved = candidate - start;
    const double length = std::sqrt(moved.squared_length());
    if (length > max_move) candidate = start + (max_move / length) * moved;
    x = candidate;
  }
  if (!result.converged && result.steps == max_steps) result.converged = std::abs(f(x, nullptr)) < tolerance;
  return result;
}

}  // namespace mlsurf
