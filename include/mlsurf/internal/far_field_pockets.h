// mlsurf: zero crossings of the far field beyond the support of every site.
#pragma once
#include <mlsurf/internal/grid_values.h>

#include <cstdint>
#include <functional>
#include <vector>

namespace mlsurf {

struct Far_field_pockets {
  std::size_t pockets = 0;     ///< pockets whose sign was turned
  std::size_t nodes = 0;       ///< nodes whose sign was turned
  std::size_t unresolved = 0;  ///< crossings between two sides larger than the cap
};

/// \brief Removes the zero crossings that lie beyond every site's support.
///
/// Far from every site f leans on the far field F (the tangent planes of the
/// nearest points), and a sign change there is no surface: beside a sharp
/// rim F can turn negative in the open air (doc/how-it-works.md, Far-field pockets).
/// For every grid edge whose two nodes are both beyond the support
/// (`beyond_support`, e.g. Mls_implicit_function_3::beyond_support) and whose
/// signs differ, the connected same-signed nodes beyond the support on each side
/// are grown in step, node by node; the side that closes first, within
/// `max_pocket_nodes`, is a pocket, and its nodes take the other sign
/// (f → −f). Pockets grow through nodes beyond the support only, so nothing near a
/// site changes. The crossings are found on `threads` threads (0: all
/// cores; `beyond_support` must be safe to call from several), the pockets
/// grown serially in brick order: the result does not depend on threads.
/// Where a turned pocket borders same-signed nodes within the support, that
/// border is now a sign change; with `evaluate` (f on a cluster of points),
/// both ends of each such edge are evaluated exactly (the pocket's end
/// negated), so the mesh does not depend on which nodes evaluate_bricks()
/// interpolated. No pocket takes a node of `kept_bricks` (sorted brick
/// keys): the hole front's (narrow_band.h), whose crossings beyond the
/// support close a hole.
Far_field_pockets remove_far_field_pockets(Grid_values& values,
                                           const std::function<bool(const Point&)>& beyond_support,
                                           std::size_t max_pocket_nodes = 1 << 16, int threads = 0,
                                           const Cluster_evaluator& evaluate = {},
                                           const std::vector<std::uint64_t>& kept_bricks = {});

}  // namespace mlsurf
