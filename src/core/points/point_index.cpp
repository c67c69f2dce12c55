// Point_index: CGAL's kd-tree behind a small index-based interface.
#include <mlsurf/point_index.h>

#include <CGAL/Fuzzy_sphere.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Search_traits_adapter.h>
#include <boost/iterator/counting_iterator.hpp>

#include <algorithm>
#include <cassert>
#include <cmath>

namespace mlsurf {

namespace {

// Maps a point index to its point, so the tree stores 8-byte indices.
struct Index_point_map {
  using key_type = std::size_t;
  using value_type = Point;
  using reference = const Point&;
  using category = boost::readable_property_map_tag;
  const std::vector<Point>* points = nullptr;
  friend reference get(const Index_point_map& m, key_type i) { return (*m.points)[i]; }
};

using Base_traits = CGAL::Search_traits_3<Epick>;
using Traits = CGAL::Search_traits_adapter<std::size_t, Index_point_map, Base_traits>;
using Distance = CGAL::Distance_adapter<std::size_t, Index_point_map, CGAL::Euclidean_distance<Base_traits>>;
using Splitter = CGAL::Sliding_midpoint<Traits>;
// With the points cache: the tree keeps the coordinates in leaf order, so a
// leaf scan reads one contiguous array instead of following each index into
// the point vector (BM_kd_tree_nearest 370 -> 277 ns, BM_kd_tree_k_nearest
// 1639 -> 1485 ns on hound.off). A search of our own over the same tree,
// with a sorted array for CGAL's priority queue, was no faster: the queries
// wait on memory.
using Kd_tree = CGAL::Kd_tree<Traits, Splitter, CGAL::Tag_true, CGAL::Tag_true>;
// Leaves of 20 points, not CGAL's 10: fewer nodes to build and to walk
// (the 1M-point bunny sample's outlier screen, mostly the tree's build,
// 0.46 -> 0.40 s; on hound.off BM_kd_tree_nearest 410 -> 385 ns,
// BM_kd_tree_k_nearest 1487 -> 1392 ns; 32 is no faster), and every search
// finds the same points.
constexpr unsigned bucket_size = 20;
using Knn = CGAL::Orthogonal_k_neighbor_search<Traits, Distance, Splitter, Kd_tree>;
using Sphere = CGAL::Fuzzy_sphere<Traits>;

}  // namespace

struct Point_index::Tree {
  Index_point_map map;
  Kd_tree tree;
  explicit Tree(const std::vector<Point>& points)
      : map{&points},
        tree(boost::counting_iterator<std::size_t>(0), boost::counting_iterator<std::size_t>(points.size()),
             Splitter(bucket_size), Traits(map)) {
    tree.build();  // built now, so concurrent const queries never race on a lazy build
  }
};

Point_index::Point_index(std::vector<Point> points, Search search)
    : points_(std::make_shared<const std::vector<Point>>(std::move(points))) {
  assert(!points_->empty());
  if (search == Search::kd_tree) tree_ = std::make_shared<const Tree>(*points_);
}

std::size_t Point_index::nearest(const Point& q) const {
  if (!tree_) {
    std::size_t best = 0;
    double best_d2 = CGAL::squared_distance(point(0), q);
    for (std::size_t i = 1; i < size(); ++i) {
      const double d2 = CGAL::squared_distance(point(i), q);
      if (d2 < best_d2) best = i, best_d2 = d2;
    }
    return best;
  }
  Knn search(tree_->tree, q, 1, 0, true, Distance(tree_->map));
  return search.begin()->first;
}

void Point_index::k_nearest(const Point& q, std::size_t k, std::vector<std::size_t>& out) const {
  out.clear();
  if (k == 0) return;
  if (!tree_) {
    std::vector<std::pair<double, std::size_t>> all(size());
    for (std::size_t i = 0; i < size(); ++i) all[i] = {CGAL::squared_distance(point(i), q), i};
    const std::size_t m = std::min(k, all.size());
    std::partial_sort(all.begin(), all.begin() + std::ptrdiff_t(m), all.end());
    for (std::size_t i = 0; i < m; ++i) out.push_back(all[i].second);
    return;
  }
  Knn search(tree_->tree, q, unsigned(k), 0, true, Distance(tree_->map));
  for (const auto& item : search) out.push_back(item.first);
}

void Point_index::within_radius(const Point& q, double r, std::vector<std::size_t>& out) const {
  out.clear();
  const double r2 = r * r;
  if (!tree_) {  // index order already
    for (std::size_t i = 0; i < size(); ++i)
      if (CGAL::squared_distance(point(i), q) < r2) out.push_back(i);
    return;
  }
  Sphere sphere(q, r, 0, tree_->tree.traits());
  tree_->tree.search(std::back_inserter(out), sphere);
  // Fuzzy_sphere may report points exactly on the sphere; keep the strict ball.
  out.erase(std::remove_if(out.begin(), out.end(),
                           [&](std::size_t i) { return CGAL::squared_distance(point(i), q) >= r2; }),
            out.end());
  std::sort(out.begin(), out.end());
}

Neighbour_distances neighbour_distances(const Point_index& index, std::size_t k) {
  return neighbour_distances(index, k, 0, index.size());
}

Neighbour_distances neighbour_distances(const Point_index& index, std::size_t k, std::size_t begin, std::size_t end) {
  const std::ptrdiff_t n = std::ptrdiff_t(end - begin);
  Neighbour_distances d{std::vector<double>(end - begin, 0.0), std::vector<double>(end - begin, 0.0)};
  // The nearest nonzero distance looks at the point and its 7 nearest others:
  // two first, as most points have no duplicate (an 8-neighbour search for
  // every point was a fifth of the fit), or the first 8 of a larger search.
  constexpr std::size_t duplicate_reach = 8;
  const std::size_t searched = std::max<std::size_t>(k + 1, 2);
#pragma omp parallel
  {
    std::vector<std::size_t> nn;
#pragma omp for schedule(static)
    for (std::ptrdiff_t s = 0; s < n; ++s) {
      const std::size_t i = std::size_t(s);  // of the range; point begin + i
      const Point& p = index.point(begin + i);
      auto distance_to = [&](std::size_t j) { return std::sqrt(CGAL::squared_distance(p, index.point(j))); };
      index.k_nearest(p, searched, nn);  // the point itself first, or one of its duplicates
      d.kth[i] = distance_to(nn.back());
      if (searched < duplicate_reach && nn.size() == searched && d.kth[i] == 0)
        index.k_nearest(p, duplicate_reach, nn);
      for (std::size_t m = 0; m < std::min(nn.size(), duplicate_reach); ++m) {
        const double distance = distance_to(nn[m]);
        if (distance > 0) {
          d.nearest[i] = distance;
          break;
        }
      }
    }
  }
  return d;
}

double mean_spacing(const Neighbour_distances& distances) {
  // Summed serially, in index order, so the result does not depend on threads.
  double sum = 0;
  std::size_t counted = 0;
  for (double d : distances.nearest)
    if (d > 0) sum += d, ++counted;
  return counted ? sum / double(counted) : 0;
}

Spacing_statistics spacing_statistics(const Point_index& index) {
  Spacing_statistics s;
  if (index.size() < 2) return s;
  const Neighbour_distances distances = neighbour_distances(index, 1);
  s.mean = mean_spacing(distances);
  double squares = 0;
  std::size_t counted = 0;
  for (double d : distances.nearest) {
    if (!(d > 0)) continue;
    squares += (d - s.mean) * (d - s.mean);
    s.smallest = counted ? std::min(s.smallest, d) : d;
    s.largest = std::max(s.largest, d);
    ++counted;
  }
  s.deviation = counted ? std::sqrt(squares / double(counted)) : 0;
  return s;
}

double mean_spacing(const Point_index& index) {
  if (index.size() < 2) return 0;
  return mean_spacing(neighbour_distances(index, 1));
}

std::vector<double> kth_neighbour_distances(const Point_index& index, std::size_t k) {
  return neighbour_distances(index, k).kth;
}

}  // namespace mlsurf
