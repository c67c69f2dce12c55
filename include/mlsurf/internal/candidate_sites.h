// The sites of the MLS fit, and the candidates a cluster of evaluation points
// may have in support, as the gather reads them.
#pragma once
#include <cstddef>
#include <vector>

#include <mlsurf/internal/default_init_allocator.h>
#include <mlsurf/internal/support_sites.h>

namespace mlsurf::internal {

/// One site of the fit: position, value (constraint MLS) or normal (the
/// point-based methods; constraint MLS keeps the input point's own at its
/// zero site, for the far field), weight radius.
struct Site {
  double x, y, z;
  double d;
  double nx, ny, nz;
  double h;         ///< weight radius
  double support2;  ///< squared support radius
};
/// Filled in parallel after a resize (see Default_init_allocator).
using Site_array = std::vector<Site, Default_init_allocator<Site>>;

/// \brief The candidate sites of one cluster of evaluation points (a brick,
/// a part of one, or a single point), one array per field, in increasing
/// site index.
///
/// Every node's gather tests every candidate. Read through a list of indices
/// from the 72-byte Site records, the candidates of a brick (a few thousand,
/// a few hundred KiB) did not stay in L1 cache, and the loads were most of the
/// gather's time; copied once per cluster they are read in sequence, 32 bytes
/// per candidate for the distance test, and that test vectorises.
struct Candidate_sites {
  std::size_t count = 0;
  std::vector<double> x, y, z, support2, d, h, inv_h;  // inv_h = 1 / h
  std::vector<double> nx, ny, nz;

  /// count rounded up to whole blocks (site_block); the arrays hold this
  /// many, the padding never in support (support2 = −1).
  std::size_t padded() const { return padded_count(count); }

  /// The sites `indices` (increasing) of `sites`.
  void assign(const Site_array& sites, const std::vector<std::size_t>& indices) {
    count = indices.size();
    const std::size_t n = padded();
    for (std::vector<double>* a : {&x, &y, &z, &support2, &d, &h, &inv_h, &nx, &ny, &nz}) a->resize(n);
    for (std::size_t q = 0; q < count; ++q) {
      const Site& s = sites[indices[q]];
      x[q] = s.x, y[q] = s.y, z[q] = s.z, support2[q] = s.support2, d[q] = s.d, h[q] = s.h, inv_h[q] = 1 / s.h;
      nx[q] = s.nx, ny[q] = s.ny, nz[q] = s.nz;
    }
    pad();
  }

  /// Fills the entries from count to padded() with sites never in support.
  void pad() {
    for (std::size_t q = count; q < padded(); ++q) {
      x[q] = y[q] = z[q] = d[q] = nx[q] = ny[q] = nz[q] = 0, h[q] = inv_h[q] = 1, support2[q] = -1;
    }
  }
};

}  // namespace mlsurf::internal
