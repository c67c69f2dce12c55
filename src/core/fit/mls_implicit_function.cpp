// Mls_implicit_function_3: evaluation one point, a batch or a cluster at a
// time, and what the function tells about itself.
#include "mls_state.h"

#include <mlsurf/internal/threads.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace mlsurf {

namespace {

using internal::Candidate_sites;
using internal::Support_sites;

}  // namespace

Mls_implicit_function_3::FT Mls_implicit_function_3::value_and_gradient(const Point& x,
                                                                       Vector* gradient) const noexcept {
  thread_local Candidate_sites candidates;
  thread_local Support_sites nb;
  // A hair wider than the support, so the exact test in gather() decides.
  state_->candidates_within(x, state_->support * (1 + 1e-9), candidates);
  return state_->evaluate(x, candidates, nb, gradient);
}

Vector Mls_implicit_function_3::gradient(const Point& x) const noexcept {
  Vector g;
  value_and_gradient(x, &g);
  return g;
}

void Mls_implicit_function_3::evaluate(const std::vector<Point>& xs, std::vector<double>& values,
                                       int threads) const {
  values.resize(xs.size());
  const std::ptrdiff_t n = std::ptrdiff_t(xs.size());
#pragma omp parallel for schedule(dynamic, 64) num_threads(team_size(threads))
  for (std::ptrdiff_t i = 0; i < n; ++i) values[std::size_t(i)] = (*this)(xs[std::size_t(i)]);
}

void Mls_implicit_function_3::evaluate_cluster(const Point* xs, std::size_t n, double* values,
                                               Vector* gradients) const noexcept {
  evaluate_cluster(xs, n, values, gradients, nullptr);
}

void Mls_implicit_function_3::evaluate_cluster(const Point* xs, std::size_t n, double* values,
                                               const internal::Site_tile& tile) const noexcept {
  evaluate_cluster(xs, n, values, nullptr, &tile);
}

std::shared_ptr<const internal::Site_tile> Mls_implicit_function_3::sites_near(
    const std::function<bool(const Point&, double)>& near) const {
  return state_->made_tile(near);
}

bool Mls_implicit_function_3::sites_on_request() const { return state_->sites_on_request; }

void Mls_implicit_function_3::evaluate_cluster(const Point* xs, std::size_t n, double* values, Vector* gradients,
                                               const internal::Site_tile* tile) const noexcept {
  if (n == 0) return;
  thread_local Support_sites nb;
  thread_local std::vector<std::uint32_t> order;
  thread_local std::vector<unsigned char> octants;
  // One search for the cluster's bounding ball, copied into one array per
  // field; then a part of 16 nodes or more is split by the octants of its
  // bounding box, each octant keeping of the part's candidates those within
  // its own reach, until the parts are small (a brick: 512, 64, then 8
  // nodes), so each node tests the sites near its part only.
  order.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) order[i] = i;
  // Centre of the bounding box of xs[order[begin..end)], and the radius that
  // reaches every site in support of one of them.
  const double support = state_->support;
  auto reach = [&](std::size_t begin, std::size_t end, Point& centre) {
    CGAL::Bbox_3 box;  // empty: the first point sets it
    for (std::size_t q = begin; q < end; ++q) box += xs[order[q]].bbox();
    centre = Point((box.xmin() + box.xmax()) / 2, (box.ymin() + box.ymax()) / 2, (box.zmin() + box.zmax()) / 2);
    double spread2 = 0;
    for (std::size_t q = begin; q < end; ++q) spread2 = std::max(spread2, CGAL::squared_distance(centre, xs[order[q]]));
    return (support + std::sqrt(spread2)) * (1 + 1e-9);  // a hair wider: gather() decides exactly
  };
  Point centre;
  const double radius = reach(0, n, centre);
  // The nodes whose cap needs the winding number wait for it, so that one
  // traversal of its tree serves them all (Winding_number::evaluate).
  thread_local std::vector<State::Cap_query> waiting;
  thread_local std::vector<std::uint32_t> waiting_nodes;
  waiting.clear(), waiting_nodes.clear();
  auto evaluate_one = [&](std::size_t i, const Candidate_sites& list) {
    Vector* gradient = gradients ? gradients + i : nullptr;
    const double v = state_->fitted(xs[i], list, nb, gradient);
    State::Cap_query q;
    if (state_->winding && state_->cap_query(xs[i], v, nb, q)) {
      waiting.push_back(q);
      waiting_nodes.push_back(std::uint32_t(i));
    } else if (values) {
      values[i] = v;
    }
  };
  constexpr int max_depth = 8;  // parts of equal nodes do not split
  thread_local std::vector<Candidate_sites> levels(max_depth + 1);
  state_->cluster_candidates(centre, radius, tile, levels[0]);
  auto split = [&](auto& self, std::size_t begin, std::size_t end, const Point& c, int depth) -> void {
    const Candidate_sites& list = levels[std::size_t(depth)];
    if (end - begin < 16 || depth == max_depth) {
      for (std::size_t q = begin; q < end; ++q) evaluate_one(order[q], list);
      return;
    }
    for (std::size_t q = begin; q < end; ++q) {
      const Point& x = xs[order[q]];
      octants[order[q]] = (x.x() > c.x()) | (x.y() > c.y()) << 1 | (x.z() > c.z()) << 2;
    }
    std::stable_sort(order.begin() + std::ptrdiff_t(begin), order.begin() + std::ptrdiff_t(end),
                     [&](std::uint32_t a, std::uint32_t b) { return octants[a] < octants[b]; });
    for (std::size_t part = begin; part < end;) {
      std::size_t part_end = part;
      while (part_end < end && octants[order[part_end]] == octants[order[part]]) ++part_end;
      Point part_centre;
      const double reach2 = CGAL::square(reach(part, part_end, part_centre));
      const double at[3] = {part_centre.x(), part_centre.y(), part_centre.z()};
      // In index order, as the fits sum.
      internal::select_candidates(list, at, reach2, levels[std::size_t(depth) + 1]);
      self(self, part, part_end, part_centre, depth + 1);
      part = part_end;
    }
  };
  octants.resize(n);
  split(split, 0, n, centre, 0);
  if (waiting.empty()) return;
  thread_local std::vector<Point> at;
  thread_local std::vector<double> w;
  thread_local std::vector<Vector> grad_w;
  at.clear();
  for (std::uint32_t i : waiting_nodes) at.push_back(xs[i]);
  w.resize(at.size()), grad_w.resize(at.size());
  state_->winding->evaluate(at.data(), at.size(), w.data(), gradients ? grad_w.data() : nullptr);
  for (std::size_t k = 0; k < waiting.size(); ++k) {
    const std::uint32_t i = waiting_nodes[k];
    const double v = state_->cap(waiting[k], w[k], grad_w[k], gradients ? gradients + i : nullptr);
    if (values) values[i] = v;
  }
}

Mls_implicit_function_3::FT Mls_implicit_function_3::far_field(const Point& x) const noexcept {
  return state_->far_field(x, nullptr);
}

CGAL::Bbox_3 Mls_implicit_function_3::bbox() const { return state_->stats.bbox; }

Epick::Sphere_3 Mls_implicit_function_3::bounding_sphere() const {
  const CGAL::Bbox_3& b = state_->stats.bbox;
  const Point centre((b.xmin() + b.xmax()) / 2, (b.ymin() + b.ymax()) / 2, (b.zmin() + b.zmax()) / 2);
  const double r = state_->stats.diagonal / 2 + 2 * state_->support;
  return Epick::Sphere_3(centre, r * r);
}

Point Mls_implicit_function_3::get_inner_point() const {
  const State& s = *state_;
  const std::size_t n = s.input.size(), stride = std::max<std::size_t>(1, n / 1000);
  Point best = s.input.point(0);
  double least = HUGE_VAL;
  for (std::size_t i = 0; i < n; i += stride) {
    const Point x = s.input.point(i) - s.h * s.normals[i];
    const double f = (*this)(x);
    if (f < least) least = f, best = x;
  }
  return best;
}

const Mls_options& Mls_implicit_function_3::options() const { return state_->options; }
double Mls_implicit_function_3::radius() const { return state_->h; }
const Noise_estimate& Mls_implicit_function_3::noise() const { return state_->noise; }

double Mls_implicit_function_3::normal_disagreement() const {
  const State& s = *state_;
  const std::size_t n = s.input.size(), stride = std::max<std::size_t>(1, n / 4000);
  std::size_t pairs = 0, opposed = 0;
  std::vector<std::size_t> near;
  for (std::size_t i = 0; i < n; i += stride) {
    const Point& p = s.input.point(i);
    s.input.k_nearest(p, 9, near);  // the point itself among them
    for (std::size_t j : near) {
      const Vector e = s.input.point(j) - p;
      const double length2 = e.squared_length(), across = s.normals[i] * e;
      if (j == i || length2 == 0 || across * across > 0.5 * length2) continue;
      ++pairs;
      opposed += s.normals[i] * s.normals[j] < 0;
    }
  }
  return pairs ? double(opposed) / double(pairs) : 0.0;
}
double Mls_implicit_function_3::support_radius() const { return state_->support; }
double Mls_implicit_function_3::hole_margin() const { return state_->winding ? state_->hole_margin : 0.0; }
void Mls_implicit_function_3::negative(const std::vector<Point>& xs, std::vector<char>& inside, int threads) const {
  inside.assign(xs.size(), 0);
  constexpr std::size_t chunk = 64;  // nearby queries share the winding tree's traversal
  const std::ptrdiff_t chunks = std::ptrdiff_t((xs.size() + chunk - 1) / chunk);
  // Beyond the support f < 0 only where w > τ (the cap makes f > 0 wherever
  // w < τ, and the pocket fill needs w > 1 − τ(d) ≥ 0.6).
  const bool settle_by_w = state_->winding != nullptr;
#pragma omp parallel num_threads(team_size(threads))
  {
    double w[chunk];
#pragma omp for schedule(dynamic, 1)
    for (std::ptrdiff_t c = 0; c < chunks; ++c) {
      const std::size_t begin = std::size_t(c) * chunk, n = std::min(chunk, xs.size() - begin);
      if (settle_by_w) state_->winding->evaluate(xs.data() + begin, n, w, nullptr);
      for (std::size_t i = begin; i < begin + n; ++i) {
        const bool maybe = !settle_by_w || w[i - begin] > State::hole_level || !beyond_support(xs[i]);
        inside[i] = maybe && (*this)(xs[i]) < 0;
      }
    }
  }
}

bool Mls_implicit_function_3::beyond_support(const Point& x) const {
  if (state_->sites_on_request) return !state_->any_made_site_within(x, state_->support);
  return !state_->sites_index().any_within(x, state_->support);
}
double Mls_implicit_function_3::mean_spacing() const { return state_->stats.mean_spacing; }
double Mls_implicit_function_3::diagonal() const { return state_->stats.diagonal; }
std::size_t Mls_implicit_function_3::site_count() const {
  return state_->sites_on_request ? state_->made_site_count() : state_->sites.size();
}
const Constraint_set* Mls_implicit_function_3::constraints() const {
  const State& state = *state_;
  if (state.constraints_on_request) {
    std::call_once(state.constraints_restored, [&] { state.rebuilt_constraints = state.own_constraints(); });
    return state.rebuilt_constraints.get();
  }
  if (!state.constraints) return nullptr;
  std::call_once(state.constraints_restored, [&] {
    Constraint_set& set = *state.constraints;
    if (!set.positions.empty() || state.options.method != Mls_options::Method::constraint) return;
    const std::vector<std::uint32_t>& order = state.sites_index().order();
    set.positions.resize(order.size());
    set.values.resize(order.size());
    for (std::size_t q = 0; q < order.size(); ++q)
      set.positions[order[q]] = state.sites_index().point(q), set.values[order[q]] = state.sites.d[q];
  });
  return state.constraints.get();
}
std::size_t Mls_implicit_function_3::dropped_offsets() const {
  if (state_->constraints_on_request) return state_->own_dropped_offsets;
  return state_->constraints ? state_->constraints->dropped_offsets : 0;
}
const Rbf_interpolant* Mls_implicit_function_3::rbf() const { return state_->rbf.get(); }
const Mpu_function* Mls_implicit_function_3::mpu() const { return state_->mpu.get(); }
int Mls_implicit_function_3::csrbf_iterations() const { return state_->csrbf_iterations; }
double Mls_implicit_function_3::csrbf_residual() const { return state_->csrbf_residual; }

}  // namespace mlsurf

