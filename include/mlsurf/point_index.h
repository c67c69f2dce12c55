// mlsurf: kd-tree neighbourhoods over a point set.
#pragma once
#include <mlsurf/types.h>

#include <memory>
#include <vector>

namespace mlsurf {

/// \brief A CGAL kd-tree (Search_traits_3 through an index adapter) over a
/// fixed set of points, answering nearest, k-nearest and radius queries by
/// point index.
///
/// The tree is built in the constructor, so every query is const and safe to
/// call from many threads at once. Copies share the tree.
///
/// Search::brute_force answers the same queries by scanning every point: the
/// reference the tree is tested against, and what the viewer runs to show
/// what the tree saves. Results are the same either way (ties in nearest()
/// and k_nearest() aside).
class Point_index {
 public:
  enum class Search { kd_tree, brute_force };

  /// \param points the indexed points (copied). Must not be empty.
  /// \param search the kd-tree, or the brute-force scan that tests it
  explicit Point_index(std::vector<Point> points, Search search = Search::kd_tree);

  Search search() const { return tree_ ? Search::kd_tree : Search::brute_force; }

  std::size_t size() const { return points_->size(); }
  const std::vector<Point>& points() const { return *points_; }
  const Point& point(std::size_t i) const { return (*points_)[i]; }

  /// Index of a point nearest to `q` (the lowest index among exact ties is
  /// not guaranteed).
  std::size_t nearest(const Point& q) const;

  /// The `k` points nearest to `q`, closest first (fewer if size() < k).
  void k_nearest(const Point& q, std::size_t k, std::vector<std::size_t>& out) const;

  /// Every point with ‖p − q‖ < r, in increasing index order (a fixed order
  /// keeps sums over neighbourhoods bit-identical however they are found).
  void within_radius(const Point& q, double r, std::vector<std::size_t>& out) const;

 private:
  struct Tree;
  std::shared_ptr<const std::vector<Point>> points_;
  std::shared_ptr<const Tree> tree_;  // null for Search::brute_force
};

/// \brief Per indexed point, in index order, from one k-nearest search: the
/// distance to its nearest other point at a nonzero distance (among its 7
/// nearest others, searched again where the k nearest are all duplicates;
/// 0 if those 7 are too) and to its k-th nearest other point (as
/// kth_neighbour_distances). The MLS function needs both, the spacing and the
/// winding number's areas, and one search per point costs about two thirds
/// of two.
struct Neighbour_distances {
  std::vector<double> nearest;
  std::vector<double> kth;
};
Neighbour_distances neighbour_distances(const Point_index& index, std::size_t k);
/// The same for the points [begin, end) of the index (a part of a shared
/// run's share): entry i is point begin + i's.
Neighbour_distances neighbour_distances(const Point_index& index, std::size_t k, std::size_t begin, std::size_t end);

/// \brief Mean distance from each point to its nearest other point: the
/// scale every data-relative default in mlsurf is measured in.
/// Duplicate points count with their nonzero nearest distance, so the value
/// stays positive as long as the points are not all identical.
double mean_spacing(const Point_index& index);
/// The same mean from distances already found: the mean of the nonzero
/// `nearest` distances, summed in index order (0 if there are none).
double mean_spacing(const Neighbour_distances& distances);

/// The spread of the nearest-neighbour distances: how evenly a cloud is
/// sampled (a resampling's holes show in `largest`, its clusters in `smallest`).
struct Spacing_statistics {
  double mean = 0;       ///< mean_spacing()
  double deviation = 0;  ///< standard deviation of the nonzero distances
  double smallest = 0;   ///< the smallest nonzero one
  double largest = 0;    ///< the largest
};
Spacing_statistics spacing_statistics(const Point_index& index);

/// \brief Distance from each indexed point to its k-th nearest other point
/// (the farthest there is, when the index holds k points or fewer), in index
/// order: a local density scale (adaptive radii, the winding number's areas).
std::vector<double> kth_neighbour_distances(const Point_index& index, std::size_t k);

}  // namespace mlsurf
