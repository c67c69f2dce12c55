// mlsurf: the regular grid the implicit function is sampled on.
#pragma once
#include <mlsurf/types.h>

#include <array>
#include <limits>
#include <string>

namespace mlsurf {

/// \brief A regular grid: an origin, a right-handed orthonormal frame, a
/// cell size and a cell count per axis (anisotropic allowed). Node (i,j,k)
/// sits at origin + Σ_a index_a · cell_size_a · axes[a], 0 ≤ index_a ≤ cells[a].
struct Grid_3 {
  Point origin = CGAL::ORIGIN;
  std::array<Vector, 3> axes{Vector(1, 0, 0), Vector(0, 1, 0), Vector(0, 0, 1)};
  std::array<double, 3> cell_size{1, 1, 1};
  std::array<int, 3> cells{1, 1, 1};

  Point node(long i, long j, long k) const {
    return origin + (double(i) * cell_size[0]) * axes[0] + (double(j) * cell_size[1]) * axes[1] +
           (double(k) * cell_size[2]) * axes[2];
  }
  /// Coordinates of x in units of cells along each axis.
  std::array<double, 3> to_grid(const Point& x) const {
    const Vector d = x - origin;
    return {d * axes[0] / cell_size[0], d * axes[1] / cell_size[1], d * axes[2] / cell_size[2]};
  }
  std::size_t node_count() const {
    return std::size_t(cells[0] + 1) * std::size_t(cells[1] + 1) * std::size_t(cells[2] + 1);
  }
  bool axis_aligned() const {
    return axes[0] == Vector(1, 0, 0) && axes[1] == Vector(0, 1, 0) && axes[2] == Vector(0, 0, 1);
  }
};

/// \brief How to lay a grid over the data.
struct Grid_options {
  enum class Alignment {
    axis,  ///< the world axes
    pca    ///< the principal axes of the points: tighter for tilted shapes (luigi.off)
  };
  Alignment alignment = Alignment::axis;
  /// Cells along each axis of the data's box padded by make_grid's margin
  /// (the grid itself is then cropped to its reach). {n, 0, 0}: n cells
  /// along the longest side, cubic cells; {0, 0, 0}: chosen from the data
  /// (see make_grid).
  std::array<int, 3> resolution{0, 0, 0};
  /// Cubic cells of this absolute size; overrides `resolution` when > 0.
  double cell_size = 0;
  /// Upper bound on cells along any axis, protecting against typos.
  int max_cells = 4096;

  /// \throws Error on negative or absurd values.
  void validate() const;
  /// Parses "N" or "NX,NY,NZ". \throws Error
  static std::array<int, 3> parse_resolution(const std::string& text);
  static Alignment parse_alignment(const std::string& text);  ///< \throws Error
  static const char* alignment_name(Alignment alignment);     ///< as parse_alignment() reads it
};

/// \brief A grid around `points`, extended by `margin` (absolute) on every
/// side plus one cell, so the band around the data stays inside it.
/// Without an explicit resolution, the cell is about the mean spacing (one
/// node per sample: finer adds no information), with 64 to 256 cells along
/// the longest side. The resolution counts cells across that padded box.
///
/// With `reach` < `margin`, the grid is then cropped to the data's box
/// extended by `reach` plus one to two cells, on the same lattice: a closed
/// surface does not reach farther than about a spacing beyond its points,
/// so the crop only cuts what closes a hole at the data's edge (an open
/// base), flat at the data's extent instead of a dome bulging past it.
/// \throws Error on invalid options or an empty point set.
Grid_3 make_grid(const std::vector<Point>& points, const Grid_options& options, double margin,
                 double mean_spacing, double reach = std::numeric_limits<double>::infinity());

}  // namespace mlsurf
