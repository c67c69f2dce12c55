// The sites of the MLS fit, and the candidates a cluster of evaluation points
// may have in support, as the gather reads them.
#pragma once
#include <mlsurf/types.h>
#include <mlsurf/internal/cell_index.h>
#include <mlsurf/internal/support_sites.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace mlsurf::internal {

/// The sites of the fit, in the order of their Cell_index, which holds
/// their positions: each one's value (constraint MLS), the input point whose
/// normal it carries (the point-based methods; constraint MLS the input
/// point's own at its zero site, for the far field) and its weight radius.
/// What every site shares is kept once (a 1M-point cloud's 3M constraint
/// sites: 12 bytes each here, against 72 as whole records).
struct Site_array {
  static constexpr std::uint32_t no_normal = 0xffffffffu;
  std::vector<double> d;
  std::vector<std::uint32_t> normal_of;  ///< index into the normals, or no_normal
  std::vector<double> radius;            ///< the weight radius h of each site; empty: `uniform_radius`
  double uniform_radius = 0;
  double support_factor = 1;  ///< support radius / h

  std::size_t size() const { return d.size(); }
  double h(std::size_t i) const { return radius.empty() ? uniform_radius : radius[i]; }
};

/// \brief The candidate sites of one cluster of evaluation points (a brick,
/// a part of one, or a single point), one array per field, in increasing
/// site index.
///
/// Every node's gather tests every candidate. Read through a list of indices
/// from the sites, the candidates of a brick (a few thousand, a few hundred
/// KiB) did not stay in L1 cache, and the loads were most of the gather's
/// time; copied once per cluster they are read in sequence, 32 bytes per
/// candidate for the distance test, and that test vectorises.
struct Candidate_sites {
  std::size_t count = 0;
  std::vector<double> x, y, z, support2, d, h, inv_h;  // inv_h = 1 / h
  std::vector<double> nx, ny, nz;

  /// count rounded up to whole blocks (site_block); the arrays hold this
  /// many, the padding never in support (support2 = −1).
  std::size_t padded() const { return padded_count(count); }

  /// The sites `indices` (increasing) of `sites`, whose positions are
  /// `cells`' and whose normals index `normals`.
  void assign(const Site_array& sites, const Cell_index& cells, const std::vector<Vector>& normals,
              const std::vector<std::size_t>& indices) {
    resize(indices.size());
    for (std::size_t q = 0; q < count; ++q) {
      const std::size_t i = indices[q];
      put(q, cells.point(i), sites.d[i], sites.h(i), sites.support_factor, sites.normal_of[i], normals);
    }
    pad();
  }

  /// Room for `n` candidates (then put() each, and pad()).
  void resize(std::size_t n) {
    count = n;
    for (std::vector<double>* a : {&x, &y, &z, &support2, &d, &h, &inv_h, &nx, &ny, &nz}) a->resize(padded());
  }
  /// Candidate q: a site at p of value `value`, weight radius `radius`, and
  /// the normal normals[normal_of] (none: Site_array::no_normal).
  void put(std::size_t q, const Point& p, double value, double radius, double support_factor, std::uint32_t normal_of,
           const std::vector<Vector>& normals) {
    x[q] = p.x(), y[q] = p.y(), z[q] = p.z(), d[q] = value;
    h[q] = radius, inv_h[q] = 1 / radius, support2[q] = (radius * support_factor) * (radius * support_factor);
    const Vector nv = normal_of == Site_array::no_normal ? Vector(0, 0, 0) : normals[normal_of];
    nx[q] = nv.x(), ny[q] = nv.y(), nz[q] = nv.z();
  }

  /// Fills the entries from count to padded() with sites never in support.
  void pad() {
    for (std::size_t q = count; q < padded(); ++q) {
      x[q] = y[q] = z[q] = d[q] = nx[q] = ny[q] = nz[q] = 0, h[q] = inv_h[q] = 1, support2[q] = -1;
    }
  }
};

}  // namespace mlsurf::internal
