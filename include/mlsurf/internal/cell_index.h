// Radius queries over the MLS sites through a uniform grid of cells.
#pragma once
#include <mlsurf/types.h>

#include <cstdint>
#include <vector>

namespace mlsurf::internal {

/// The cells a Cell_index sorts into: an origin, a side and the counts of
/// cells along each axis. Indexes of parts of one point set that share the
/// whole set's lattice (Cell_index(points, lattice)) order the points they
/// hold as the whole set's index does.
struct Cell_lattice {
  double origin[3] = {0, 0, 0};
  double inverse_cell = 0;
  int cells[3] = {1, 1, 1};
  /// The lattice a Cell_index over `n` points within [lo, hi] chooses for
  /// cells of side `cell`: coarser where the row table would outgrow the points.
  static Cell_lattice fit(const double lo[3], const double hi[3], std::size_t n, double cell);
  /// The cell of coordinate x along `axis`, clamped to the lattice.
  int cell_of(double x, int axis) const;
};

/// \brief The sites sorted into cubic cells, row by row: a row is the cells
/// of one (y, z) pair, rows in increasing z·ny + y, the points of a row in
/// increasing x cell. The index renumbers the points in that order
/// (order()), so a query that walks its rows in increasing order reports
/// them in increasing index with no sort.
///
/// Why not CGAL's kd-tree, which answers the other queries: the fits sum
/// their sites in index order, so every query's result had to be sorted, and
/// the sort took as long as the tree's search; and the tree over the 3N
/// constraint sites of a 1M-point cloud took a second to build, where this
/// is a counting sort. With cells of half the support, a support query
/// tests the points of 5 × 5 rows, each a short contiguous run in memory.
class Cell_index {
 public:
  /// \param cell the cells' side (made coarser where the row table would
  ///   outgrow the points).
  /// \param scan answer every query by testing every point, in the same
  ///   order: the brute force that shows what the cells save, with results
  ///   equal bit for bit.
  Cell_index(const std::vector<Point>& points, double cell, bool scan = false);
  /// The same, sorting `points` into place rather than copying them: the
  /// index then holds the only copy (a 1M-point cloud's 3M constraint
  /// sites: 69 MiB fewer while it is built).
  Cell_index(std::vector<Point>&& points, double cell, bool scan = false);
  /// Points of a larger set, sorted on that set's lattice: given in the
  /// order of their indices in the larger set, they come out in the order
  /// its index gives them, their rows a window of its rows.
  Cell_index(std::vector<Point>&& points, const Cell_lattice& lattice);

  std::size_t size() const { return points_.size(); }
  /// The point at index i (in the index's order).
  const Point& point(std::size_t i) const { return points_[i]; }
  /// For each index, the position of its point in the constructor's vector.
  const std::vector<std::uint32_t>& order() const { return order_; }
  /// Every point with ‖p − q‖ < r, in increasing index order.
  void within_radius(const Point& q, double r, std::vector<std::size_t>& out) const;
  /// True when some point has ‖p − q‖ < r.
  bool any_within(const Point& q, double r) const;
  /// True when some point has ‖p − q‖² < `squared`, compared as squares:
  /// a point exactly that far is not nearer.
  bool any_nearer(const Point& q, double squared) const;

 private:
  // Calls visit(i) for the points of the cells the box [q − r, q + r]
  // overlaps, in increasing index, until visit returns false.
  template <class Visit>
  void for_each_in_box(const Point& q, double r, const Visit& visit) const;
  int cell_of(double x, int axis) const;
  // Everything but points_ and cell_x_: the cells, the rows and order_;
  // returns each point's x cell, in the points' own order.
  std::vector<std::int32_t> sort_into_cells(const std::vector<Point>& points, double cell);
  // The same on a given lattice, this index's cells the window of it its points occupy.
  std::vector<std::int32_t> sort_into_cells(const std::vector<Point>& points, const Cell_lattice& lattice);
  void place(std::vector<Point>&& points, const std::vector<std::int32_t>& x_of);

  bool scan_ = false;
  Cell_lattice lattice_;  // the whole set's
  int first_[3] = {0, 0, 0};  // this index's first cell of the lattice on each axis
  int cells_[3] = {1, 1, 1};  // and its cells from there
  std::vector<Point> points_;
  std::vector<std::int32_t> cell_x_;       // x cell of each point
  std::vector<std::uint32_t> row_start_;  // first index of each row; one more entry at the end
  std::vector<std::uint32_t> order_;
};

}  // namespace mlsurf::internal
