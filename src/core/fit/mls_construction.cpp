// Building an Mls_implicit_function_3: the Hilbert order, the scales, the
// sites (constraints or points), the far field's prior and the hole cap.
#include "mls_state.h"

#include <mlsurf/internal/sorted_points.h>

#include <mlsurf/error.h>
#include <mlsurf/internal/hilbert_order.h>
#include <mlsurf/internal/threads.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

namespace mlsurf {

namespace {

using internal::Candidate_sites;
using internal::Site_array;
using internal::Support_sites;

}  // namespace

// Cells of half the support (see Cell_index); Point_index::Search::brute_force
// scans them all instead.
void Mls_implicit_function_3::State::index_sites(const std::vector<Point>& positions) {
  const bool scan = options.neighbour_search == Point_index::Search::brute_force;
  site_index = std::make_unique<internal::Cell_index>(positions, support / 2, scan);
}
void Mls_implicit_function_3::State::index_sites(std::vector<Point>&& positions) {
  const bool scan = options.neighbour_search == Point_index::Search::brute_force;
  site_index = std::make_unique<internal::Cell_index>(std::move(positions), support / 2, scan);
}

// One radius for every site where the points share one, else one each (of
// the right size, filled by the caller).
void Mls_implicit_function_3::State::set_site_radii(const std::vector<double>& point_radius, double factor) {
  sites.support_factor = factor;
  sites.uniform_radius = h;
  const bool uniform = std::all_of(point_radius.begin(), point_radius.end(), [&](double r) { return r == h; });
  sites.radius.assign(uniform ? 0 : site_index->size(), h);
}

// The weight radius of each input point's sites (see Mls_options::adaptive_radius).
std::unique_ptr<Constraint_set> Mls_implicit_function_3::State::own_constraints() const {
  Constraint_set set = build_constraints(input, normals, constraint_epsilon, options.max_halvings);
  for (std::uint32_t& source : set.sources) source = caller_order[source];
  std::vector<double> caller_epsilons(set.epsilons.size());
  for (std::size_t q = 0; q < caller_order.size(); ++q) caller_epsilons[caller_order[q]] = set.epsilons[q];
  set.epsilons = std::move(caller_epsilons);
  return std::make_unique<Constraint_set>(std::move(set));
}

std::vector<double> Mls_implicit_function_3::State::point_radii() const {
  std::vector<double> radii(input.size(), h);
  if (!options.adaptive_radius || input.size() < 7) return radii;
  const std::vector<double> d6 = kth_neighbour_distances(input, 6);
  double mean = 0;
  for (double d : d6) mean += d;
  mean /= double(d6.size());
  if (!(mean > 0)) return radii;
  for (std::size_t i = 0; i < radii.size(); ++i) radii[i] = h * std::clamp(d6[i] / mean, 1.0, 3.0);
  return radii;
}

// Median total weight at the input points: what "fully supported" means here.
double Mls_implicit_function_3::State::typical_weight_sum() const {
  const std::size_t n = input.size(), stride = std::max<std::size_t>(1, n / 1000);
  std::vector<double> sums((n + stride - 1) / stride);
  const std::ptrdiff_t samples = std::ptrdiff_t(sums.size());
#pragma omp parallel
  {
    Candidate_sites candidates;
    Support_sites nb;
#pragma omp for schedule(static)
    for (std::ptrdiff_t q = 0; q < samples; ++q) {
      const Point& p = input.point(std::size_t(q) * stride);
      candidates_within(p, support * (1 + 1e-9), candidates);
      gather(p, candidates, nb);
      sums[std::size_t(q)] = internal::weight_sum(nb);
    }
  }
  std::nth_element(sums.begin(), sums.begin() + long(sums.size() / 2), sums.end());
  return sums[sums.size() / 2];
}

Mls_implicit_function_3::Mls_implicit_function_3(const Point_cloud& cloud, const Mls_options& options)
    : Mls_implicit_function_3(cloud, nullptr, options) {}

Mls_implicit_function_3::Mls_implicit_function_3(const Point_cloud& cloud, Constraint_set constraints,
                                                 const Mls_options& options)
    : Mls_implicit_function_3(cloud, std::make_unique<Constraint_set>(std::move(constraints)), options) {}

Mls_implicit_function_3::Mls_implicit_function_3(const Point_cloud& cloud, const Mls_options& options,
                                                 const Band_sharing& sharing)
    : Mls_implicit_function_3(cloud, nullptr, options, &sharing) {}

Mls_implicit_function_3::Mls_implicit_function_3(const Point_cloud& cloud, const Mls_options& options,
                                                 const Band_sharing* sharing,
                                                 std::shared_ptr<const internal::Sorted_points> sorted)
    : Mls_implicit_function_3(cloud, nullptr, options, sharing, std::move(sorted)) {}

namespace {

// `cloud` with its points (and normals) in the given order.
Point_cloud reordered(const Point_cloud& cloud, const std::vector<std::uint32_t>& order) {
  Point_cloud out;
  out.invalid_normals = cloud.invalid_normals;
  out.points = internal::in_order(cloud.points, order);
  out.normals = internal::in_order(cloud.normals, order);  // none where the cloud has none
  return out;
}

}  // namespace

// The function works on the input in Hilbert order, so points near in space
// are near in memory: the constraint build and every gather then walk the
// sites with few cache misses (1M-point bunny sample at resolution 256:
// 16.9 s → 11.9 s, most of it in building the constraints). What the caller
// sees is indexed as the caller's cloud: a constraint's source and ε_i.
Mls_implicit_function_3::Mls_implicit_function_3(const Point_cloud& caller_cloud, std::unique_ptr<Constraint_set> given,
                                                 const Mls_options& options, const Band_sharing* sharing,
                                                 std::shared_ptr<const internal::Sorted_points> sorted) {
  options.validate();
  if (sharing) sharing->validate();
  if (caller_cloud.size() < 2) throw Error("MLS needs at least 2 points");
  for (std::size_t i = 0; i < caller_cloud.size(); ++i) {
    const Point& p = caller_cloud.points[i];
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
      throw Error("point " + std::to_string(i) + " has a NaN or infinite coordinate; remove it first");
  }
  if (caller_cloud.size() > std::numeric_limits<std::uint32_t>::max())
    throw Error("MLS takes at most 2^32 - 1 points");
  const bool given_constraints = given != nullptr;  // `given` is moved from below
  if (sorted && !sorted->sorts(caller_cloud.points, options.neighbour_search)) sorted.reset();
  // The shape's statistics (bounds, principal axes, duplicates) do not
  // depend on the order: found while the order is (1M points: 0.13 s of 0.4).
  std::vector<std::uint32_t> order;  // sorted position -> caller's index
  Cloud_statistics stats;
  std::exception_ptr failure[2];  // an exception may not leave an OpenMP block
#pragma omp parallel
#pragma omp single
  {
#pragma omp task default(shared)
    try {
      stats = compute_shape_statistics(caller_cloud);
    } catch (...) {
      failure[0] = std::current_exception();
    }
    try {
      order = sorted ? sorted->order : internal::hilbert_order(caller_cloud.points);  // its tasks share the team
    } catch (...) {
      failure[1] = std::current_exception();
    }
#pragma omp taskwait
  }
  for (const std::exception_ptr& e : failure)
    if (e) std::rethrow_exception(e);
  require_reconstructible(caller_cloud, stats, true, 4);
  std::vector<std::uint32_t> position(order.size());  // caller's index -> sorted position
  for (std::uint32_t q = 0; q < order.size(); ++q) position[order[q]] = q;
  // The state takes the sorted copy over: the one copy of the cloud the fit
  // holds (shared with `sorted`'s index where that was given).
  std::shared_ptr<State> state;
  if (sorted) {
    state = std::make_shared<State>(sorted->index, internal::in_order(caller_cloud.normals, order), options);
  } else {
    state = std::make_shared<State>(reordered(caller_cloud, order), options);
  }
  // One search per point gives the spacing and, for the hole cap, the
  // winding number's areas.
  const std::size_t k = options.cap_holes ? internal::Winding_number::area_neighbours : 1;
  Neighbour_distances distances;
  if (sharing && sharing->shared()) {  // each part its share of the searches
    const std::size_t n = state->input.size();
    const Neighbour_distances mine = neighbour_distances(state->input, k, sharing->first(n), sharing->end(n));
    distances.nearest = sharing->gather_shares(mine.nearest, n);
    distances.kth = sharing->gather_shares(mine.kth, n);
  } else {
    distances = neighbour_distances(state->input, k);
  }
  stats.mean_spacing = mlsurf::mean_spacing(distances);
  state->stats = std::move(stats);
  state->h = options.radius.resolve(state->stats.mean_spacing, state->stats.diagonal);
  if (options.method == Mls_options::Method::automatic || options.noise_radius > 0)
    state->noise = estimate_noise(state->input);
  if (options.method == Mls_options::Method::automatic)  // a given constraint set is fitted as such
    state->options.method = state->noise.is_noise() && !given ? Mls_options::Method::apss
                                                              : Mls_options::Method::constraint;
  if (options.noise_radius > 0 && state->noise.is_noise())
    state->h = std::max(state->h, options.noise_radius * state->noise.sigma);
  const std::vector<double> point_radius = state->point_radii();
  const double factor = options.weight.support_factor();
  state->support = *std::max_element(point_radius.begin(), point_radius.end()) * factor;
  // The built-in constraints start from ε, at most max_epsilon_radius × h.
  state->constraint_epsilon = options.epsilon.resolve(state->stats.mean_spacing, state->stats.diagonal);
  if (options.max_epsilon_radius > 0)
    state->constraint_epsilon = std::min(state->constraint_epsilon, options.max_epsilon_radius * state->h);
  state->caller_order = std::move(order);
  if (state->options.method == Mls_options::Method::rbf) {
    // One global function through the constraints; its sites, for the
    // support, the far field and the hole cap, are the points.
    if (given) throw Error("a constraint set is only used by the constraint method");
    state->constraints = state->own_constraints();
    state->rbf = std::make_unique<Rbf_interpolant>(state->constraints->positions, state->constraints->values,
                                                   options.rbf, state->stats.mean_spacing, state->stats.diagonal);
  }
  using Method = Mls_options::Method;
  const Method method = state->options.method;
  const bool on_request = sharing && sharing->sites_on_request() && state->options.sites_split_by_region();
  if (on_request) {
    state->make_sites_on_request(point_radius, factor, *sharing);
  } else if (method == Method::constraint) {
    if (given) {
      const Constraint_set& set = *given;
      if (set.values.size() != set.size() || set.sources.size() != set.size() || set.size() == 0)
        throw Error("a constraint set needs one value and one source point per position");
      for (std::uint32_t i : set.sources)
        if (i >= state->input.size()) throw Error("a constraint's source point is not in the cloud");
      state->constraints = std::move(given);
    } else {
      state->constraints = state->own_constraints();
    }
    const Constraint_set& set = *state->constraints;
    const std::size_t site_count = set.size();
    state->index_sites(std::move(state->constraints->positions));  // the sites' own from here on
    // In parallel: the reads are scattered (1M points: 0.4 s serial).
    const std::vector<std::uint32_t>& site_order = state->sites_index().order();
    state->set_site_radii(point_radius, factor);
    Site_array& sites = state->sites;
    sites.d.resize(site_count);
    sites.normal_of.resize(site_count);
    const std::ptrdiff_t count = std::ptrdiff_t(site_count);
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t q = 0; q < count; ++q) {
      const std::uint32_t j = site_order[std::size_t(q)];
      const std::uint32_t source = position[set.sources[j]];
      sites.d[std::size_t(q)] = set.values[j];
      sites.normal_of[std::size_t(q)] = set.values[j] == 0 ? source : Site_array::no_normal;
      if (!sites.radius.empty()) sites.radius[std::size_t(q)] = point_radius[source];
    }
    if (given) {  // its positions and values are the sites' now; constraints() restores them on request
      state->constraints->values = std::vector<double>();
    } else {  // built again on request
      state->own_dropped_offsets = state->constraints->dropped_offsets;
      state->constraints.reset();
      state->constraints_on_request = true;
    }
  } else {
    if (given) throw Error("a constraint set is only used by the constraint method");
    // Every other method fits the points themselves, with their normals.
    if (state->options.method == Mls_options::Method::mpu)
      state->mpu = std::make_unique<Mpu_function>(state->input, state->normals, options.mpu, state->stats.mean_spacing,
                                                  state->stats.diagonal, state->support,
                                                  state->noise.is_noise() ? state->noise.sigma : 0.0);
    state->index_sites(state->input.points());
    state->set_site_radii(point_radius, factor);
    Site_array& sites = state->sites;
    sites.d.assign(state->input.size(), 0.0);
    sites.normal_of = state->sites_index().order();
    if (!sites.radius.empty())
      for (std::size_t q = 0; q < state->input.size(); ++q) sites.radius[q] = point_radius[sites.normal_of[q]];
  }
  if (!state->constraints_on_request) std::vector<std::uint32_t>().swap(state->caller_order);  // no rebuild to map
  if (state->options.method == Mls_options::Method::csrbf) state->solve_csrbf();
  state->zero_sites_are_points = !given_constraints;
  state->smallest_support = *std::min_element(point_radius.begin(), point_radius.end()) * factor;
  state->typical_weight = state->typical_weight_sum();
  state->prior_weight = options.far_field_weight * state->typical_weight;
  if (options.cap_holes) {
    state->winding = std::make_unique<internal::Winding_number>(state->input.points(), state->normals, distances.kth);
    state->hole_margin = options.hole_margin.resolve(state->stats.mean_spacing, state->stats.diagonal);
    state->level_ramp_start = 0.5 * state->support;
    state->level_ramp_end = 1.5 * state->support;
    state->fill_pockets = options.fill_pockets;
  }
  state_ = std::move(state);
}

}  // namespace mlsurf
