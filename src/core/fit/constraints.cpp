#include <mlsurf/constraints.h>
#include <mlsurf/error.h>
#include <mlsurf/internal/cell_index.h>
#include <mlsurf/internal/offset_epsilons.h>
#include <mlsurf/io.h>

#include <cmath>

namespace mlsurf {

namespace {

// True when no input point is strictly closer to q than p_i is.
bool owns_offset(const internal::Cell_index& cells, const Point& p, const Point& q) {
  return !cells.any_nearer(q, CGAL::squared_distance(p, q));
}

}  // namespace

Constraint_set build_constraints(const Point_cloud& cloud, const Point_index& index, double epsilon,
                                 int max_halvings) {
  if (cloud.size() != index.size() || cloud.normals.size() != cloud.size())
    throw Error("build_constraints needs one normal per point and the index over the cloud's points");
  return build_constraints(index, cloud.normals, epsilon, max_halvings);
}

namespace internal {

std::vector<double> offset_epsilons(const Point_index& index, const std::vector<Vector>& normals, double epsilon,
                                    int max_halvings, std::size_t begin, std::size_t end) {
  if (!(epsilon > 0) || !std::isfinite(epsilon)) throw Error("the constraints' epsilon must be positive and finite");
  const std::vector<Point>& points = index.points();
  std::vector<double> eps(end - begin, 0.0);
  // Two searches a point, each for any point nearer than the one it came
  // from: cells of ε answer them from a few points each, where the
  // kd-tree's nearest-point searches took a seventh of a 1M-point fit.
  const internal::Cell_index cells(points, epsilon, index.search() == Point_index::Search::brute_force);
  const std::ptrdiff_t count = std::ptrdiff_t(end - begin);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t s = 0; s < count; ++s) {
    const std::size_t i = begin + std::size_t(s);
    const Point& p = points[i];
    const Vector& normal = normals[i];
    double e = epsilon;
    for (int h = 0; h <= max_halvings; ++h, e *= 0.5) {
      if (owns_offset(cells, p, offset_site(p, e, normal)) && owns_offset(cells, p, offset_site(p, -e, normal))) {
        eps[std::size_t(s)] = e;
        break;
      }
    }
  }
  return eps;
}

}  // namespace internal

Constraint_set build_constraints(const Point_index& index, const std::vector<Vector>& normals, double epsilon,
                                 int max_halvings) {
  if (normals.size() != index.size()) throw Error("build_constraints needs one normal per indexed point");
  const std::vector<Point>& points = index.points();
  const std::size_t n = points.size();
  std::vector<double> eps = internal::offset_epsilons(index, normals, epsilon, max_halvings, 0, n);
  Constraint_set set;
  set.positions.reserve(3 * n);
  set.values.reserve(3 * n);
  set.kinds.reserve(3 * n);
  set.sources.reserve(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    set.positions.push_back(points[i]);
    set.values.push_back(0.0);
    set.kinds.push_back(Constraint_set::Kind::surface);
    set.sources.push_back(std::uint32_t(i));
    if (eps[i] == 0.0) {
      ++set.dropped_offsets;
      continue;
    }
    set.positions.push_back(internal::offset_site(points[i], eps[i], normals[i]));
    set.values.push_back(eps[i]);
    set.kinds.push_back(Constraint_set::Kind::outside);
    set.sources.push_back(std::uint32_t(i));
    set.positions.push_back(internal::offset_site(points[i], -eps[i], normals[i]));
    set.values.push_back(-eps[i]);
    set.kinds.push_back(Constraint_set::Kind::inside);
    set.sources.push_back(std::uint32_t(i));
  }
  set.epsilons = std::move(eps);
  return set;
}

void write_constraints(const std::string& path, const Constraint_set& constraints) {
  std::vector<Rgb> colors;
  colors.reserve(constraints.size());
  for (Constraint_set::Kind k : constraints.kinds)
    colors.push_back(k == Constraint_set::Kind::surface   ? Rgb{0, 0, 255}
                     : k == Constraint_set::Kind::outside ? Rgb{255, 0, 0}
                                                          : Rgb{0, 255, 0});
  write_points(path, constraints.positions, {}, colors);
}

}  // namespace mlsurf
