// Normal estimation through CGAL's point-set processing, keeping attributes aligned.
#include <mlsurf/error.h>
#include <mlsurf/internal/orientation_confidence.h>
#include <mlsurf/internal/winding_consistency.h>
#include <mlsurf/normals.h>
#include <mlsurf/point_index.h>
#include <mlsurf/scale_estimation.h>

#include <CGAL/Monge_via_jet_fitting.h>
#include <CGAL/linear_least_squares_fitting_3.h>
#include <CGAL/mst_orient_normals.h>
#include <CGAL/property_map.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <tuple>
#include <utility>

#include "cloud_searches.h"
#include "tree_orientation.h"

namespace mlsurf {

void Normal_estimation_options::validate() const {
  if (k != 0 && (k < 3 || k > 1000))
    throw Error("the neighbour count k must be in 3..1000 (or 0: from the data), got " + std::to_string(k));
}

int Normal_estimation_options::auto_k(const std::vector<Point>& points) { return auto_k(Point_index(points)); }

namespace {

constexpr int clean_k = 12;

// auto_k() from a noise estimate already made on `index`.
int automatic_k(const Point_index& index, const Noise_estimate& noise) {
  constexpr int largest_k = 192;
  if (!noise.is_noise()) return clean_k;
  const double sigma_in_spacings = noise.sigma / mean_spacing(index);
  const double k = 25 * 3.14159265358979323846 * sigma_in_spacings * sigma_in_spacings;
  return int(std::clamp(std::ceil(k), double(clean_k), double(largest_k)));
}

}  // namespace

int Normal_estimation_options::auto_k(const Point_index& index) { return automatic_k(index, estimate_noise(index)); }

namespace {

// WNNC's cut width falls from 4 to ½ mean spacings over 20 iterations:
// half the reference code's 40, as good on the assignment files (hound.off
// 6.9% flipped against 7.1%, the others 0 to 0.2% against 0 to 0.4%) at
// half the cost (doc/normals.md).
constexpr double wnnc_width_min = 0.5, wnnc_width_max = 4.0;
constexpr int wnnc_iterations = 20;

constexpr const char* estimator_names[] = {"pca", "jet", "auto"};  // in Method's order
constexpr const char* orientation_names[] = {"mst",       "cgal-mst", "wnnc", "viewpoint",
                                            "reference", "none",     "auto"};  // Orientation's order

}  // namespace

Normal_estimation_options::Method Normal_estimation_options::parse_method(const std::string& name) {
  for (int m = 0; m < 3; ++m)
    if (name == estimator_names[m]) return Method(m);
  throw Error("unknown normal estimator '" + name + "'; use auto, pca or jet");
}

const char* Normal_estimation_options::method_name(Method method) { return estimator_names[int(method)]; }

Normal_estimation_options::Orientation Normal_estimation_options::parse_orientation(const std::string& name) {
  for (int o = 0; o < 7; ++o)
    if (name == orientation_names[o]) return Orientation(o);
  throw Error("unknown orientation '" + name + "'; use auto, mst, cgal-mst, wnnc, viewpoint, reference or none");
}

const char* Normal_estimation_options::orientation_name(Orientation orientation) {
  return orientation_names[int(orientation)];
}

namespace {

using internal::Cloud_searches;

// The share of points whose orientation_confidence() is low, read on at
// most 20000 evenly strided ones: the same ones for both orientations.
double low_confidence_share(const Point_cloud& cloud) {
  const std::size_t stride = std::max<std::size_t>(1, (cloud.size() + 19999) / 20000);
  const std::vector<double> confidence = internal::orientation_confidence(cloud.points, cloud.normals, stride);
  const auto low = std::count_if(confidence.begin(), confidence.end(), [](double c) {
    return c < Normal_estimation_options::auto_low_confidence;
  });
  return double(low) / double(confidence.size());
}

// Whether `points` holds fewer than `count` distinct points; `scratch` is
// overwritten.
bool fewer_distinct_than(const std::vector<Point>& points, std::size_t count, std::vector<Point>& scratch) {
  scratch = points;
  std::sort(scratch.begin(), scratch.end());
  return std::size_t(std::unique(scratch.begin(), scratch.end()) - scratch.begin()) < count;
}

// The unit normal of the least-squares plane through `neighbourhood`, as
// CGAL's pca_estimate_normals fits it.
Vector plane_normal(const std::vector<Point>& neighbourhood) {
  CGAL::Epick::Plane_3 plane;
  CGAL::linear_least_squares_fitting_3(neighbourhood.begin(), neighbourhood.end(), plane, CGAL::Dimension_tag<0>());
  const Vector n = plane.orthogonal_vector();
  const double length = std::sqrt(n.squared_length());
  return length > 0 ? n / length : Vector(0, 0, 1);
}

// fit(neighbourhood) for every point, its `count` nearest (the point first),
// in parallel and along the Hilbert order, so that consecutive searches read
// the same parts of the tree (1M torus samples, PCA: 8.1 s in one thread in
// the cloud's order, 3.7 s on two, 2.5 s on two along the curve). Each
// point's fit is its own, so the result does not depend on the threads.
template <class Fit>
std::vector<Vector> fit_neighbourhoods(const Cloud_searches& searches, unsigned count, const Fit& fit) {
  const std::vector<Point>& points = searches.points();
  std::vector<Vector> normals(points.size());
#pragma omp parallel
  {
    std::vector<std::size_t> near;
    std::vector<Point> neighbourhood;
#pragma omp for schedule(dynamic, 1024)
    for (std::ptrdiff_t t = 0; t < std::ptrdiff_t(points.size()); ++t) {
      const std::size_t i = searches.order[std::size_t(t)];
      searches.index.k_nearest(points[i], count, near);
      neighbourhood.clear();
      for (std::size_t j : near) neighbourhood.push_back(points[j]);
      normals[i] = fit(neighbourhood);
    }
  }
  return normals;
}

// The jet's unit normals: CGAL's jet_estimate_normals fits the same quadric
// (degree 2, Monge degree 1) to the same k nearest, but with the first
// point its search returns as the fit's origin, which need not be the
// point, and in one thread without TBB.
std::vector<Vector> jet_directions(const Cloud_searches& searches, unsigned k) {
  return fit_neighbourhoods(searches, k, [](const std::vector<Point>& neighbourhood) {
    constexpr unsigned degree = 2, monge_degree = 1, quadric_coefficients = 6;
    thread_local std::vector<Point> scratch;
    // A quadric through fewer distinct points is undetermined (and crashes
    // CGAL's fit): the plane instead.
    if (fewer_distinct_than(neighbourhood, quadric_coefficients, scratch)) return plane_normal(neighbourhood);
    CGAL::Monge_via_jet_fitting<Epick> fitting;
    return fitting(neighbourhood.begin(), neighbourhood.end(), degree, monge_degree).normal_direction();
  });
}

// Unit normals of a local fit of each point's k neighbours, of any sign, in
// the cloud's order. PCA fits the point and its k nearest, as CGAL's
// pca_estimate_normals does; the jet the k nearest, the point among them.
std::vector<Vector> fitted_directions(const Cloud_searches& searches, unsigned k,
                                      Normal_estimation_options::Method method) {
  if (method == Normal_estimation_options::Method::jet) return jet_directions(searches, k);
  return fit_neighbourhoods(searches, k + 1, plane_normal);
}

// Method::automatic's test: the jet where the noise leaves 12 neighbours
// (auto_k()) enough, and k is no fewer: its quadric needs more than a plane.
bool jet_fits(unsigned k, const std::function<int()>& automatic_k) {
  return k >= unsigned(clean_k) && automatic_k() == clean_k;
}

// estimate_normals() after its checks, for every orientation but the
// automatic one, with `searches` made on cloud.points; `automatic_k` gives
// the k that options.k = 0 stands for, and tells Method::automatic whether
// the noise leaves 12 neighbours enough for the jet.
Normal_estimation_report estimate_and_orient(Point_cloud& cloud, const Cloud_searches& searches,
                                             const Normal_estimation_options& options,
                                             const std::function<int()>& automatic_k) {
  using Orientation = Normal_estimation_options::Orientation;
  using Method = Normal_estimation_options::Method;
  Normal_estimation_report report;
  report.points = cloud.size();
  report.orientation = options.orientation;
  if (options.orientation == Orientation::wnnc) {
    // The whole normal, not only a sign for the local fit's: the gradient of
    // the global field is nearer the surface's normal where a plane fit spans
    // two sheets or a sparse neighbourhood (doc/normals.md).
    const double spacing = mean_spacing(searches.index);
    std::vector<Vector> normals = internal::winding_consistency_normals(
        cloud.points, wnnc_width_min * spacing, wnnc_width_max * spacing, wnnc_iterations, options.progress);
    if (normals.empty()) throw Cancelled();
    cloud.normals = std::move(normals);
    cloud.invalid_normals = 0;
    return report;
  }

  const unsigned k = unsigned(options.k > 0 ? options.k : std::min<int>(automatic_k(), int(cloud.size()) - 1));
  report.k = int(k);
  report.method = options.method == Method::jet || (options.method == Method::automatic && jet_fits(k, automatic_k))
                      ? Method::jet
                      : Method::pca;
  // The tree needs neighbours to connect the sheet, not to average noise:
  // past 24 an automatic k only adds edges (and time, and memory).
  const unsigned tree_k = options.k > 0 ? k : std::min(k, 24u);
  std::vector<Vector> normals = fitted_directions(searches, k, report.method);

  if (options.orientation == Orientation::cgal_mst) {
    // (point, normal, original index): the index survives MST's reordering.
    using Item = std::tuple<Point, Vector, std::size_t>;
    std::vector<Item> items;
    items.reserve(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) items.emplace_back(cloud.points[i], normals[i], i);
    const auto parameters = CGAL::parameters::point_map(CGAL::Nth_of_tuple_property_map<0, Item>())
                                .normal_map(CGAL::Nth_of_tuple_property_map<1, Item>());
    const auto unoriented = CGAL::mst_orient_normals(items, tree_k, parameters);
    report.unoriented = std::size_t(items.end() - unoriented);
    for (const Item& item : items) normals[std::get<2>(item)] = std::get<1>(item);
  }
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    Vector& n = normals[i];
    if (options.orientation == Orientation::viewpoint && (options.viewpoint - cloud.points[i]) * n < 0) n = -n;
    if (options.orientation == Orientation::reference && cloud.normals[i] * n < 0) n = -n;
  }
  if (options.orientation == Orientation::mst) report.components = internal::orient_along_tree(searches, normals, int(tree_k));
  cloud.normals = std::move(normals);
  cloud.invalid_normals = 0;
  return report;
}

// An orientation replaces another only where it leaves fewer than half as
// many points with a low orientation_confidence().
constexpr double clearly_fewer_doubtful = 0.5;

// Method::automatic where the jet fits, after the tree of PCA normals
// `by_pca` (its `report`), which left `pca_share` doubtful points: the jet's
// directions, oriented by their own tree where that leaves clearly fewer
// doubtful points (a 50k sample of daratech, doc/normals.md), else given
// by_pca's signs (horse.off: the jet's tree turns a patch of the tail).
Normal_estimation_report jet_with_the_surer_signs(Point_cloud& cloud, const Cloud_searches& searches,
                                                 Normal_estimation_options tree,
                                                 const std::function<int()>& automatic_k,
                                                 Normal_estimation_report report, std::vector<Vector> by_pca,
                                                 double pca_share) {
  tree.method = Normal_estimation_options::Method::jet;
  report.method = tree.method;
  if (pca_share > 0) {  // with no doubtful point left, no tree can be surer
    estimate_and_orient(cloud, searches, tree, automatic_k);
    if (low_confidence_share(cloud) < clearly_fewer_doubtful * pca_share) return report;
  } else {
    cloud.normals = jet_directions(searches, unsigned(report.k));
  }
  for (std::size_t i = 0; i < by_pca.size(); ++i)
    if (cloud.normals[i] * by_pca[i] < 0) cloud.normals[i] = -cloud.normals[i];
  return report;
}

// The tree, then WNNC where the tree leaves doubt (Orientation::automatic).
// One noise estimate decides the tree's k, whether WNNC may run and, for
// Method::automatic, the estimator. Both choices read the tree of PCA
// normals, on which WNNC's was measured: oriented along the jet's instead,
// luigi.off leaves too few doubtful points to hand over (doc/normals.md).
Normal_estimation_report orient_automatically(Point_cloud& cloud, const Normal_estimation_options& options) {
  using Orientation = Normal_estimation_options::Orientation;
  using Method = Normal_estimation_options::Method;
  const Cloud_searches searches(cloud.points);
  const Noise_estimate noise = estimate_noise(searches.index);
  std::optional<int> k;  // made on first use, once
  const auto k_from_noise = [&] {
    if (!k) k = automatic_k(searches.index, noise);
    return *k;
  };
  Normal_estimation_options tree = options;
  tree.orientation = Orientation::mst;
  if (tree.method == Method::automatic) tree.method = Method::pca;
  const Normal_estimation_report report = estimate_and_orient(cloud, searches, tree, k_from_noise);
  const bool jet = options.method == Method::automatic && jet_fits(unsigned(report.k), k_from_noise);
  if (noise.is_noise() && !jet) return report;
  const double by_tree = low_confidence_share(cloud);
  const auto keep_tree = [&] {
    return jet ? jet_with_the_surer_signs(cloud, searches, tree, k_from_noise, report, cloud.normals /* a copy */, by_tree)
             : report;
  };
  if (noise.is_noise() || by_tree <= Normal_estimation_options::auto_low_share) return keep_tree();
  Point_cloud global;
  global.points = cloud.points;
  Normal_estimation_options wnnc = options;
  wnnc.orientation = Orientation::wnnc;
  const Normal_estimation_report by_wnnc_report = estimate_and_orient(global, searches, wnnc, k_from_noise);
  if (low_confidence_share(global) >= clearly_fewer_doubtful * by_tree) return keep_tree();
  cloud.normals = std::move(global.normals);
  return by_wnnc_report;
}

}  // namespace

Normal_estimation_report estimate_normals(Point_cloud& cloud, const Normal_estimation_options& options) {
  options.validate();
  using Orientation = Normal_estimation_options::Orientation;
  // An explicit k is checked before any work; the automatic one is at most
  // a fraction of the points.
  if (options.k > 0 && cloud.size() <= std::size_t(options.k))
    throw Error("normal estimation with k = " + std::to_string(options.k) + " needs more than " +
                std::to_string(options.k) + " points, got " + std::to_string(cloud.size()));
  if (cloud.size() < 10)
    throw Error("normal estimation needs at least 10 points, got " + std::to_string(cloud.size()));
  if (options.orientation == Orientation::reference && !cloud.has_normals())
    throw Error("orientation along reference normals needs a cloud that has normals");

  if (options.orientation == Orientation::automatic) return orient_automatically(cloud, options);
  std::optional<int> k;  // auto_k(), made on first use, once
  return estimate_and_orient(cloud, Cloud_searches(cloud.points), options, [&] {
    if (!k) k = Normal_estimation_options::auto_k(cloud.points);
    return *k;
  });
}

Normal_comparison compare_normals(const std::vector<Vector>& estimated, const std::vector<Vector>& reference) {
  if (estimated.empty() || estimated.size() != reference.size())
    throw Error("comparing normals needs two non-empty lists of equal size");
  std::vector<double> angles;
  angles.reserve(estimated.size());
  for (std::size_t i = 0; i < estimated.size(); ++i) {
    const double la = std::sqrt(estimated[i].squared_length()), lb = std::sqrt(reference[i].squared_length());
    if (!(la > 0) || !(lb > 0)) continue;  // an invalid reference normal has no angle
    const double c = std::clamp(estimated[i] * reference[i] / (la * lb), -1.0, 1.0);
    angles.push_back(std::acos(c) * 180.0 / 3.14159265358979323846);
  }
  if (angles.empty()) throw Error("no pair of valid normals to compare");
  Normal_comparison result;
  for (double a : angles) result.mean += a, result.flipped_fraction += a > 90;
  result.mean /= double(angles.size());
  result.flipped_fraction /= double(angles.size());
  std::sort(angles.begin(), angles.end());
  result.median = angles[angles.size() / 2];
  result.p95 = angles[std::min(angles.size() - 1, angles.size() * 95 / 100)];
  return result;
}

}  // namespace mlsurf
