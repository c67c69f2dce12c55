// Orientation along a spanning tree of the neighbour graph, seeded where
// the side of the surface is known.
#include "tree_orientation.h"

#include <mlsurf/error.h>
#include <mlsurf/normals.h>
#include <mlsurf/point_index.h>
#include <mlsurf/scale_estimation.h>

#include <algorithm>
#include <cmath>
#include <queue>
#include <tuple>

#include "exterior_votes.h"

namespace mlsurf {

namespace internal {

namespace {

// An edge to a facing sheet: its far end lies off the near end's plane by at
// least this fraction of its length...
constexpr double facing_height = 0.2;
// ...and each end sees at least this many neighbours on its own sheet and on
// the other, with none between the two (at 3, one false crossing on a
// curved stretch of a 50k daratech sample flipped 0.6% of its jet normals).
constexpr int facing_layer_points = 5;
// The tree's cost of a facing edge beyond the normals' disagreement: next to
// nothing, so that the tree crosses between two sheets where they face each
// other clearly rather than at a rim, whose long edges look tangent.
constexpr double facing_cost = 0.05;
// The farthest point seeds a component unless its normal is within this
// cosine of perpendicular to the way out.
constexpr double seed_min_cosine = 0.1;

}  // namespace

// A spanning forest whose roots are right by construction (the votes), so a
// wrong turn in the tree stays local.
std::size_t orient_along_tree(const Cloud_searches& searches, std::vector<Vector>& normals, int k) {
  const Point_index& index = searches.index;
  const std::vector<Point>& points = searches.points();
  const std::size_t n = points.size();
  // The searches in parallel and along the Hilbert order, into rows of
  // k + 1 (the unused ends marked with n); the symmetric lists are then
  // sorted, so they depend on neither.
  const std::size_t row = std::size_t(k) + 1;
  std::vector<std::uint32_t> nearest(n * row, std::uint32_t(n));
#pragma omp parallel
  {
    std::vector<std::size_t> nn;
#pragma omp for schedule(dynamic, 1024)
    for (std::ptrdiff_t t = 0; t < std::ptrdiff_t(n); ++t) {
      const std::size_t i = searches.order[std::size_t(t)];
      index.k_nearest(points[i], row, nn);
      std::copy(nn.begin(), nn.end(), nearest.begin() + std::ptrdiff_t(i * row));
    }
  }
  std::vector<std::vector<std::uint32_t>> neighbours(n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t q = 0; q < row; ++q) {
      const std::uint32_t j = nearest[i * row + q];
      if (j != i && j < n) neighbours[i].push_back(j), neighbours[j].push_back(std::uint32_t(i));
    }
  nearest = {};
#pragma omp parallel for schedule(dynamic, 4096)
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(n); ++i) {
    auto& list = neighbours[std::size_t(i)];
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  // Whether j lies on another sheet facing i's: j off i's plane, and i's
  // neighbours in two layers, i's and j's, with none between. Two sheets
  // that face each other across a thin gap or a thin slab have opposite
  // normals either way (a gap's point into it, a slab's out of it).
  auto layered = [&](std::size_t i, std::size_t j) {
    const Vector e = points[j] - points[i];
    const double hj = e * normals[i], length = std::sqrt(e.squared_length());
    if (!(std::abs(hj) > facing_height * length)) return false;
    int own = 0, other = 0;
    for (std::uint32_t k : neighbours[i]) {
      const double hk = (points[k] - points[i]) * normals[i];
      if (std::abs(hk) < 0.2 * std::abs(hj)) ++own;  // a fifth of the gap: the layers' own thickness
      else if (std::abs(hk - hj) < 0.2 * std::abs(hj)) ++other;
      else if (hj > 0 ? hk > 0 && hk < hj : hk < 0 && hk > hj) return false;
    }
    return own >= facing_layer_points && other >= facing_layer_points;
  };
  auto facing = [&](std::size_t i, std::size_t j) {
    if (std::abs(normals[i] * normals[j]) < 0.8) return false;  // parallel sheets only
    return layered(i, j) && layered(j, i);
  };
  Point centroid = CGAL::ORIGIN;
  {
    double x = 0, y = 0, z = 0;
    for (const Point& p : points) x += p.x(), y += p.y(), z += p.z();
    centroid = Point(x / double(n), y / double(n), z / double(n));
  }
  std::vector<std::vector<std::uint32_t>> members;  // of each component of the graph
  {
    std::vector<char> seen(n, 0);
    std::vector<std::uint32_t> stack;
    for (std::uint32_t i = 0; i < n; ++i) {
      if (seen[i]) continue;
      members.emplace_back();
      seen[i] = 1;
      stack.assign(1, i);
      while (!stack.empty()) {
        const std::uint32_t v = stack.back();
        stack.pop_back();
        members.back().push_back(v);
        for (std::uint32_t j : neighbours[v])
          if (!seen[j]) seen[j] = 1, stack.push_back(j);
      }
    }
  }
  std::vector<char> done(n, 0);
  using Entry = std::tuple<double, std::uint32_t, std::uint32_t, bool>;  // cost, to, from, facing
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  // Queues the edge from an oriented point to a neighbour. Whether the two
  // face each other does not depend on the neighbour's sign, so it is found
  // once, here.
  auto push = [&](std::uint32_t from, std::uint32_t to) {
    const double disagreement = 1 - std::abs(normals[from] * normals[to]);
    if (facing(from, to)) {
      queue.emplace(disagreement + facing_cost, to, from, true);
    } else {
      Vector e = points[to] - points[from];
      const double length = std::sqrt(e.squared_length());
      if (length > 0) e = e / length;
      queue.emplace(disagreement + std::abs(normals[from] * e) + std::abs(normals[to] * e), to, from, false);
    }
  };
  const std::vector<signed char> votes = internal::exterior_votes(points, normals, mean_spacing(index));
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!votes[i]) continue;
    if (votes[i] < 0) normals[i] = -normals[i];
    done[i] = 1;
  }
  for (std::uint32_t i = 0; i < n; ++i)
    if (votes[i])
      for (std::uint32_t j : neighbours[i])
        if (!done[j]) push(i, j);
  auto grow = [&] {
    while (!queue.empty()) {
      const auto [c, to, from, opposite] = queue.top();
      queue.pop();
      if (done[to]) continue;
      done[to] = 1;
      if ((normals[from] * normals[to] < 0) != opposite) normals[to] = -normals[to];
      for (std::uint32_t j : neighbours[to])
        if (!done[j]) push(to, j);
    }
  };
  // Every component also grows from an extreme point, where the outward
  // normal of a smooth surface is the way out: the farthest from the
  // centroid, or, where its normal is across that (an open sheet's rim), the
  // extreme along an axis whose normal tells its side best.
  for (const std::vector<std::uint32_t>& part : members) {
    std::vector<std::pair<std::uint32_t, Vector>> candidates;
    for (int axis = 0; axis < 3; ++axis)
      for (int sign : {-1, 1}) {
        Vector direction(axis == 0 ? sign : 0, axis == 1 ? sign : 0, axis == 2 ? sign : 0);
        std::uint32_t best = part.front();
        for (std::uint32_t i : part)
          if ((points[i] - CGAL::ORIGIN) * direction > (points[best] - CGAL::ORIGIN) * direction) best = i;
        candidates.emplace_back(best, direction);
      }
    {
      std::uint32_t far = part.front();
      for (std::uint32_t i : part)
        if (CGAL::squared_distance(points[i], centroid) > CGAL::squared_distance(points[far], centroid)) far = i;
      const Vector away = points[far] - centroid;
      const double length = std::sqrt(away.squared_length());
      if (length > 0) candidates.emplace_back(far, away / length);
    }
    std::pair<std::uint32_t, Vector> seed = candidates.back();
    double best = std::abs(normals[seed.first] * seed.second);
    if (best < seed_min_cosine)
      for (const auto& c : candidates) {
        const double told = std::abs(normals[c.first] * c.second);
        if ((points[c.first] - centroid) * c.second > 0 && told > best) best = told, seed = c;
      }
    if (done[seed.first]) continue;
    if (normals[seed.first] * seed.second < 0) normals[seed.first] = -normals[seed.first];
    done[seed.first] = 1;
    for (std::uint32_t j : neighbours[seed.first]) push(seed.first, j);
  }
  grow();
  return members.size();
}

}  // namespace internal

std::size_t orient_normals(const std::vector<Point>& points, std::vector<Vector>& normals, int k) {
  if (normals.size() != points.size())
    throw Error(std::to_string(points.size()) + " points but " + std::to_string(normals.size()) +
                " normals to orient; give one per point");
  if (k < 1) throw Error("normal orientation needs k of at least 1, got " + std::to_string(k));
  if (points.size() <= std::size_t(k))
    throw Error("normal orientation with k = " + std::to_string(k) + " needs more than " + std::to_string(k) +
                " points, got " + std::to_string(points.size()));
  return internal::orient_along_tree(internal::Cloud_searches(points), normals, k);
}

}  // namespace mlsurf
