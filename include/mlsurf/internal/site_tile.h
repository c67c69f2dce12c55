// The fit's sites near one part of the grid, for a process that evaluates
// that part alone (Mls_implicit_function_3::sites_near()).
#pragma once
#include <mlsurf/internal/candidate_sites.h>
#include <mlsurf/internal/cell_index.h>

#include <memory>

namespace mlsurf::internal {

/// Every site of the fit within the support of a region, indexed on the
/// lattice of the whole fit's index: a query there lists them in the order
/// the whole index does, so the sums of the fit are the same bit for bit.
struct Site_tile {
  std::unique_ptr<Cell_index> index;
  Site_array sites;
};

}  // namespace mlsurf::internal
