// Sites made on request: a part of a run shared between processes fits
// without an index of every site (see State::sites_on_request).
#include "mls_state.h"

#include <mlsurf/internal/offset_epsilons.h>

#include <algorithm>
#include <cmath>

namespace mlsurf {

namespace {

using internal::Candidate_sites;
using internal::Site_array;

// A made site, with what orders it as the whole index does: its row of
// cells, its x cell, then its index.
struct Made_site {
  std::uint64_t row;
  std::int32_t x_cell;
  std::uint32_t index;
  Point at;
  double d, h;
  std::uint32_t normal_of;
  bool operator<(const Made_site& o) const {
    return row != o.row ? row < o.row : x_cell != o.x_cell ? x_cell < o.x_cell : index < o.index;
  }
};

}  // namespace

void Mls_implicit_function_3::State::make_sites_on_request(const std::vector<double>& radii, double factor,
                                                           const Band_sharing& sharing) {
  sites_on_request = true;
  sites.support_factor = factor, sites.uniform_radius = h;
  if (!std::all_of(radii.begin(), radii.end(), [&](double r) { return r == h; })) point_radius = radii;
  const std::size_t n = input.size();
  if (!point_sites()) {
    // Each part finds the ε of its share of the points (the bulk of the
    // constraints' cost), and every part gets all of them.
    epsilons = sharing.gather_shares(internal::offset_epsilons(input, normals, constraint_epsilon, options.max_halvings,
                                                               sharing.first(n), sharing.end(n)),
                                     n);
    first_site.resize(n + 1);
    first_site[0] = 0;
    own_dropped_offsets = 0;
    for (std::size_t i = 0; i < n; ++i) {
      own_dropped_offsets += epsilons[i] == 0;
      first_site[i + 1] = first_site[i] + (epsilons[i] == 0 ? 1 : 3);
      largest_epsilon = std::max(largest_epsilon, epsilons[i]);
    }
    constraints_on_request = true;  // constraints() builds the set, as one process does
  }
  // The lattice the whole index would choose, from every site's position.
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a) lo[a] = hi[a] = input.point(0)[a];
  for (std::size_t i = 0; i < n; ++i) {
    const Point_sites p = sites_of(i);
    for (std::size_t k = 0; k < p.count; ++k)
      for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p.at[k][a]), hi[a] = std::max(hi[a], p.at[k][a]);
  }
  site_lattice = internal::Cell_lattice::fit(lo, hi, made_site_count(), support / 2);
}

Mls_implicit_function_3::State::Point_sites Mls_implicit_function_3::State::sites_of(std::size_t i) const {
  Point_sites s;
  const Point& p = input.point(i);
  s.at[0] = p, s.d[0] = 0, s.normal_of[0] = std::uint32_t(i), s.count = 1;
  if (point_sites() || epsilons[i] == 0) return s;
  // As build_constraints() orders them: the point, outside, inside.
  const double e = epsilons[i];
  s.at[1] = internal::offset_site(p, e, normals[i]), s.d[1] = e, s.normal_of[1] = Site_array::no_normal;
  s.at[2] = internal::offset_site(p, -e, normals[i]), s.d[2] = -e, s.normal_of[2] = Site_array::no_normal;
  s.count = 3;
  return s;
}

void Mls_implicit_function_3::State::made_candidates_within(const Point& centre, double radius,
                                                            Candidate_sites& out) const {
  thread_local std::vector<std::size_t> near;
  thread_local std::vector<Made_site> made;
  // An offset site lies ε from its point: search that much wider.
  input.within_radius(centre, radius + largest_epsilon * (1 + 1e-6), near);
  made.clear();
  const double r2 = radius * radius;
  for (std::size_t i : near) {
    const Point_sites p = sites_of(i);
    for (std::size_t k = 0; k < p.count; ++k) {
      const Point& at = p.at[k];
      if (!(CGAL::squared_distance(at, centre) < r2)) continue;
      const std::uint64_t row = std::uint64_t(site_lattice.cell_of(at.z(), 2)) * std::uint64_t(site_lattice.cells[1]) +
                                std::uint64_t(site_lattice.cell_of(at.y(), 1));
      const std::uint32_t index = first_site.empty() ? std::uint32_t(i) : first_site[i] + std::uint32_t(k);
      made.push_back({row, site_lattice.cell_of(at.x(), 0), index, at, p.d[k], radius_of(i), p.normal_of[k]});
    }
  }
  std::sort(made.begin(), made.end());
  out.resize(made.size());
  for (std::size_t q = 0; q < made.size(); ++q) {
    const Made_site& m = made[q];
    out.put(q, m.at, m.d, m.h, sites.support_factor, m.normal_of, normals);
  }
  out.pad();
}

bool Mls_implicit_function_3::State::any_made_site_within(const Point& x, double radius) const {
  // Every point is a site: the nearest settles it but within ε of the radius.
  const double nearest2 = CGAL::squared_distance(input.point(input.nearest(x)), x);
  if (nearest2 < radius * radius) return true;
  const double reach = radius + largest_epsilon * (1 + 1e-6);
  if (!(nearest2 < reach * reach)) return false;
  thread_local std::vector<std::size_t> near;
  input.within_radius(x, reach, near);
  const double r2 = radius * radius;
  for (std::size_t i : near) {
    const Point_sites p = sites_of(i);
    for (std::size_t k = 0; k < p.count; ++k)
      if (CGAL::squared_distance(p.at[k], x) < r2) return true;
  }
  return false;
}

std::shared_ptr<const internal::Site_tile> Mls_implicit_function_3::State::made_tile(
    const std::function<bool(const Point&, double)>& near) const {
  // Every site within the support of the region, in index order (point,
  // then its site): the tile's index then orders them as the whole index
  // does. Chosen first, so that the positions are allocated once at their
  // size, and the values made again in the index's order.
  const double reach = support * (1 + 1e-6), offset = largest_epsilon * (1 + 1e-6);
  // In parallel over runs of points, joined in their order.
  const std::size_t n = input.size(), runs = std::max<std::size_t>(1, std::min<std::size_t>(n / 4096, 256));
  std::vector<std::vector<std::uint64_t>> chosen_in(runs);  // 3 × point + site
#pragma omp parallel for schedule(dynamic, 1)
  for (std::ptrdiff_t r = 0; r < std::ptrdiff_t(runs); ++r) {
    std::vector<std::uint64_t>& mine = chosen_in[std::size_t(r)];
    for (std::size_t i = n * std::size_t(r) / runs; i < n * (std::size_t(r) + 1) / runs; ++i) {
      const Point& p = input.point(i);
      const std::size_t count = point_sites() || epsilons[i] == 0 ? 1 : 3;
      // A point this far inside the reach has every site within it; one this far out, none.
      if (reach > offset && near(p, reach - offset)) {
        for (std::size_t k = 0; k < count; ++k) mine.push_back(3 * std::uint64_t(i) + k);
        continue;
      }
      if (!near(p, reach + offset)) continue;
      const Point_sites sites_here = sites_of(i);
      for (std::size_t k = 0; k < count; ++k)
        if (near(sites_here.at[k], reach)) mine.push_back(3 * std::uint64_t(i) + k);
    }
  }
  std::size_t total = 0;
  for (const std::vector<std::uint64_t>& run : chosen_in) total += run.size();
  std::vector<std::uint64_t> chosen;
  chosen.reserve(total);
  for (std::vector<std::uint64_t>& run : chosen_in) {
    chosen.insert(chosen.end(), run.begin(), run.end());
    std::vector<std::uint64_t>().swap(run);
  }
  std::vector<Point> positions(chosen.size());
  for (std::size_t q = 0; q < chosen.size(); ++q) positions[q] = sites_of(std::size_t(chosen[q] / 3)).at[chosen[q] % 3];
  auto tile = std::make_shared<internal::Site_tile>();
  tile->index = std::make_unique<internal::Cell_index>(std::move(positions), site_lattice);
  const std::vector<std::uint32_t>& order = tile->index->order();
  Site_array& s = tile->sites;
  s.support_factor = sites.support_factor, s.uniform_radius = sites.uniform_radius;
  s.d.resize(order.size()), s.normal_of.resize(order.size());
  if (!point_radius.empty()) s.radius.resize(order.size());
  for (std::size_t q = 0; q < order.size(); ++q) {
    const std::size_t i = std::size_t(chosen[order[q]] / 3), k = std::size_t(chosen[order[q]] % 3);
    const Point_sites p = sites_of(i);
    s.d[q] = p.d[k], s.normal_of[q] = p.normal_of[k];
    if (!point_radius.empty()) s.radius[q] = point_radius[i];
  }
  return tile;
}

void Mls_implicit_function_3::State::cluster_candidates(const Point& centre, double radius,
                                                        const internal::Site_tile* tile, Candidate_sites& out) const {
  thread_local std::vector<std::size_t> indices;
  if (tile) {
    tile->index->within_radius(centre, radius, indices);
    out.assign(tile->sites, *tile->index, normals, indices);
  } else if (sites_on_request) {
    made_candidates_within(centre, radius, out);
  } else {
    sites_index().within_radius(centre, radius, indices);
    out.assign(sites, sites_index(), normals, indices);
  }
}

}  // namespace mlsurf
