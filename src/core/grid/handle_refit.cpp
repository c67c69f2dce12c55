#include <mlsurf/internal/handle_refit.h>

#include <mlsurf/internal/threads.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace mlsurf::internal {

Handle_refit::Handle_refit(const Small_handles& handles, double ramp) : ramp_(ramp) {
  const double side = 2 * handles.block();
  for (const Point& corner : handles.windows()) {
    all_.push_back(std::uint32_t(boxes_.size()));
    boxes_.push_back({corner.x(), corner.y(), corner.z(), corner.x() + side, corner.y() + side, corner.z() + side});
  }
}

double Handle_refit::weight(const Point& x, Vector* gradient) const { return weight(x, all_, gradient); }

double Handle_refit::weight(const Point& x, const std::vector<std::uint32_t>& near, Vector* gradient) const {
  if (gradient) *gradient = CGAL::NULL_VECTOR;
  double best = std::numeric_limits<double>::infinity();
  Vector away = CGAL::NULL_VECTOR;  // x minus the nearest box's nearest point
  for (std::uint32_t b : near) {
    const Box& box = boxes_[b];
    const double d[3] = {std::max({box[0] - x.x(), x.x() - box[3], 0.0}) * (x.x() < box[0] ? -1 : 1),
                         std::max({box[1] - x.y(), x.y() - box[4], 0.0}) * (x.y() < box[1] ? -1 : 1),
                         std::max({box[2] - x.z(), x.z() - box[5], 0.0}) * (x.z() < box[2] ? -1 : 1)};
    const double squared = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    if (squared < best) best = squared, away = Vector(d[0], d[1], d[2]);
    if (squared == 0) return 1;
  }
  const double distance = std::sqrt(best);
  const double u = 1 - distance / ramp_;
  if (!(u > 0)) return 0;
  if (gradient) *gradient = (-6 * u * (1 - u) / (ramp_ * distance)) * away;  // d(smoothstep)/du · du/dD · ∇D
  return u * u * (3 - 2 * u);
}

double Handle_refit::blend(const Point& x, double f, double f_refit, const Vector& g, const Vector& g_refit,
                           Vector* gradient) const {
  Vector grad_t;
  const double t = weight(x, gradient ? &grad_t : nullptr);
  if (gradient) *gradient = (1 - t) * g + t * g_refit + (f_refit - f) * grad_t;
  return (1 - t) * f + t * f_refit;
}

Handle_refit::Box Handle_refit::brick_box(const Grid_values& values, std::uint64_t key) const {
  constexpr int B = Grid_values::brick;
  const Grid_3& grid = values.grid();
  const auto b = Grid_values::decode(key);
  Box box{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
          -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (int c = 0; c < 8; ++c) {  // the corners of the brick's nodes, in a frame that may be turned
    const Point p = grid.node(long(b[0]) * B + (c & 1 ? B - 1 : 0), long(b[1]) * B + (c & 2 ? B - 1 : 0),
                              long(b[2]) * B + (c & 4 ? B - 1 : 0));
    for (int a = 0; a < 3; ++a) box[std::size_t(a)] = std::min(box[std::size_t(a)], p[a]),
                                box[std::size_t(a) + 3] = std::max(box[std::size_t(a) + 3], p[a]);
  }
  return box;
}

std::vector<std::uint32_t> Handle_refit::near(const Box& box) const {
  std::vector<std::uint32_t> found;
  for (std::uint32_t b = 0; b < boxes_.size(); ++b) {
    double squared = 0;
    for (int a = 0; a < 3; ++a) {
      const double gap = std::max({boxes_[b][std::size_t(a)] - box[std::size_t(a) + 3],
                                   box[std::size_t(a)] - boxes_[b][std::size_t(a) + 3], 0.0});
      squared += gap * gap;
    }
    if (squared < ramp_ * ramp_) found.push_back(b);
  }
  return found;
}

std::vector<std::uint64_t> Handle_refit::bricks(const Grid_values& values) const {
  std::vector<std::uint64_t> keys;
  for (std::size_t slot = 0; slot < values.brick_count(); ++slot)
    if (!values.is_uniform(slot) && !near(brick_box(values, values.key(slot))).empty()) keys.push_back(values.key(slot));
  std::sort(keys.begin(), keys.end());
  return keys;
}

void Handle_refit::blend(const Grid_values& first, Grid_values& refit, const std::vector<std::uint64_t>& keys,
                         int threads) const {
  constexpr int B = Grid_values::brick;
  const Grid_3& grid = refit.grid();
  const Scoped_team_size team(threads);
#pragma omp parallel for schedule(dynamic, 4)
  for (std::ptrdiff_t n = 0; n < std::ptrdiff_t(keys.size()); ++n) {
    const std::uint64_t key = keys[std::size_t(n)];
    const auto b = Grid_values::decode(key);
    const long from = first.slot(b[0], b[1], b[2]), to = refit.slot(b[0], b[1], b[2]);
    if (from < 0 || to < 0 || refit.is_uniform(std::size_t(to))) continue;
    const std::vector<std::uint32_t> candidates = near(brick_box(refit, key));
    const float* in = first.brick_values(std::size_t(from));
    float* out = refit.brick_values(std::size_t(to));
    for (int lk = 0; lk < B; ++lk)
      for (int lj = 0; lj < B; ++lj)
        for (int li = 0; li < B; ++li) {
          const int at = Grid_values::local_index(li, lj, lk);
          const double t =
              weight(grid.node(long(b[0]) * B + li, long(b[1]) * B + lj, long(b[2]) * B + lk), candidates, nullptr);
          out[at] = t > 0 && !std::isnan(out[at]) ? float((1 - t) * double(in[at]) + t * double(out[at])) : in[at];
        }
  }
}

void Handle_refit::swap(Grid_values& a, Grid_values& b, const std::vector<std::uint64_t>& keys) {
  for (std::uint64_t key : keys) {
    const auto c = Grid_values::decode(key);
    float* x = a.brick_values(std::size_t(a.slot(c[0], c[1], c[2])));
    float* y = b.brick_values(std::size_t(b.slot(c[0], c[1], c[2])));
    std::swap_ranges(x, x + Grid_values::brick_nodes, y);
  }
}

}  // namespace mlsurf::internal
