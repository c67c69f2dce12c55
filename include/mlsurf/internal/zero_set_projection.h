// mlsurf: Newton steps onto the zero set of an implicit function, the one
// projection that mesh vertices (reconstruct --project) and points
// (Mls_projection's implicit method) share.
#pragma once
#include <mlsurf/types.h>

#include <functional>

namespace mlsurf {

/// f(x), and ∇f(x) into *gradient when it is not null.
using Value_and_gradient = std::function<double(const Point& x, Vector* gradient)>;

struct Zero_set_projection {
  Point point;
  int steps = 0;           ///< Newton steps taken
  bool converged = false;  ///< |f| fell below the tolerance
};

/// \brief From `start`, at most `max_steps` Newton steps x ← x − f ∇f / ‖∇f‖²,
/// stopping once |f| < `tolerance` or ∇f vanishes; the total move is bounded
/// by `max_move`, so a bad gradient cannot throw the point across the shape.
Zero_set_projection project_onto_zero_set(const Value_and_gradient& f, const Point& start, int max_steps,
                                          double tolerance, double max_move);

}  // namespace mlsurf
