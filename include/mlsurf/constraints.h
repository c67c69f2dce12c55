// mlsurf: the off-surface constraint set of constraint MLS.
#pragma once
#include <mlsurf/point_index.h>
#include <mlsurf/types.h>

namespace mlsurf {

/// \brief Value constraints f(c_j) = d_j: for every input point p_i,
/// f(p_i) = 0, f(p_i + ε_i n_i) = +ε_i and f(p_i − ε_i n_i) = −ε_i.
///
/// ε_i starts at the given ε and is halved for that point until p_i is the
/// nearest input point to both offsets (a point at exactly p_i's position, a
/// duplicate, counts as p_i). After `max_halvings` halvings the point keeps
/// only its surface constraint; `dropped_offsets` counts such points, so the
/// loop always ends.
struct Constraint_set {
  std::vector<Point> positions;
  std::vector<double> values;
  /// Per input point: ε_i, or 0 where its offsets were dropped.
  std::vector<double> epsilons;
  std::size_t dropped_offsets = 0;

  enum class Kind : std::uint8_t { surface, outside, inside };
  std::vector<Kind> kinds;
  std::vector<std::uint32_t> sources;  ///< the input point each constraint comes from

  std::size_t size() const { return positions.size(); }
};

/// \param cloud points with valid unit normals
/// \param index Point_index over cloud.points
/// \param epsilon initial offset length (absolute), > 0
/// \param max_halvings how often an offset may be halved until its point is
///   the nearest to it; past that the offset is dropped
/// \throws Error when epsilon is not positive and finite.
Constraint_set build_constraints(const Point_cloud& cloud, const Point_index& index, double epsilon,
                                 int max_halvings = 30);
/// The same for the points `index` holds, with their unit `normals`
/// (one per point), without a cloud of their own.
Constraint_set build_constraints(const Point_index& index, const std::vector<Vector>& normals, double epsilon,
                                 int max_halvings = 30);

/// Writes the constraints as a coloured PLY point cloud: surface blue,
/// outside red, inside green. \throws Error on I/O failure.
void write_constraints(const std::string& path, const Constraint_set& constraints);

}  // namespace mlsurf
