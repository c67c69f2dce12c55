// Reconstruction-vs-reference metrics: area-uniform samples, exact distances
// through a CGAL AABB tree, and CGAL's self-intersection test.
#include <mlsurf/error.h>
#include <mlsurf/mesh_sampling.h>
#include <mlsurf/metrics.h>
#include <mlsurf/point_index.h>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <sstream>

#include <mlsurf/internal/threads.h>

namespace mlsurf {

void Metric_options::validate() const {
  if (samples < 100) throw Error("metrics need at least 100 samples per surface");
  if (f_score_fractions.empty()) throw Error("give at least one F-score threshold");
  for (double f : f_score_fractions)
    if (!(f > 0 && f < 1)) throw Error("F-score thresholds are fractions of the reference's size, in (0, 1)");
}

const F_score& Surface_metrics::f_score_at(double fraction) const {
  for (const F_score& f : f_scores)
    if (std::abs(f.fraction - fraction) < 1e-12) return f;
  throw Error("no F-score was measured at " + std::to_string(fraction));
}

namespace {

// `closest(p)`: the distance from p to the other surface and its unit normal there.
template <class Closest>
One_way_distance measure(const Point_cloud& samples, const Closest& closest, const std::vector<double>& taus,
                         int threads) {
  const std::size_t n = samples.size();
  std::vector<double> distance(n), alignment(n);
#pragma omp parallel for schedule(dynamic, 1024) num_threads(team_size(threads))
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(n); ++i) {
    const auto [d, normal] = closest(samples.points[i]);
    distance[i] = d;
    alignment[i] = samples.normals[i] * normal;
  }
  One_way_distance r;
  r.within.assign(taus.size(), 0);
  double sum = 0, sum_squares = 0, sum_abs = 0, sum_signed = 0;  // sequential: the same sums on any team
  for (std::size_t i = 0; i < n; ++i) {
    sum += distance[i], sum_squares += distance[i] * distance[i];
    sum_abs += std::abs(alignment[i]), sum_signed += alignment[i];
    r.max = std::max(r.max, distance[i]);
    for (std::size_t t = 0; t < taus.size(); ++t) r.within[t] += distance[i] <= taus[t];
  }
  r.mean = sum / double(n);
  r.rms = std::sqrt(sum_squares / double(n));
  r.normal_consistency = sum_abs / double(n);
  r.oriented_normal_consistency = sum_signed / double(n);
  for (double& w : r.within) w /= double(n);
  return r;
}

double longest_side(const Triangle_mesh& mesh) {
  if (mesh.vertices.empty()) throw Error("the reference mesh has no vertices");
  const CGAL::Bbox_3 box = CGAL::bbox_3(mesh.vertices.begin(), mesh.vertices.end());
  return std::max({box.xmax() - box.xmin(), box.ymax() - box.ymin(), box.zmax() - box.zmin()});
}

Point_cloud samples_of(const Triangle_mesh& mesh, const Metric_options& options, std::uint64_t seed,
                       const char* role) {
  Mesh_sample_options o;
  o.count = options.samples;
  o.seed = seed;
  try {
    return sample_mesh(mesh, o);
  } catch (const Error& e) {
    throw Error(std::string("the ") + role + " cannot be sampled: " + e.what());
  }
}

Surface_metrics combine(std::string distance, const Metric_options& options, double size, One_way_distance accuracy,
                        One_way_distance completeness) {
  Surface_metrics m;
  m.distance = std::move(distance);
  m.samples = options.samples;
  m.reference_size = size;
  m.accuracy = std::move(accuracy);
  m.completeness = std::move(completeness);
  m.chamfer_l1 = 0.5 * (m.accuracy.mean + m.completeness.mean);
  m.chamfer_l2 = 0.5 * (m.accuracy.rms * m.accuracy.rms + m.completeness.rms * m.completeness.rms);
  m.hausdorff = std::max(m.accuracy.max, m.completeness.max);
  m.normal_consistency = 0.5 * (m.accuracy.normal_consistency + m.completeness.normal_consistency);
  for (std::size_t t = 0; t < options.f_score_fractions.size(); ++t) {
    F_score f;
    f.fraction = options.f_score_fractions[t];
    f.tau = f.fraction * size;
    f.precision = m.accuracy.within[t];
    f.recall = m.completeness.within[t];
    f.f = f.precision + f.recall > 0 ? 2 * f.precision * f.recall / (f.precision + f.recall) : 0;
    m.f_scores.push_back(f);
  }
  return m;
}

std::vector<double> thresholds(const Metric_options& options, double size) {
  std::vector<double> taus;
  for (double f : options.f_score_fractions) taus.push_back(f * size);
  return taus;
}

// Exact closest points on a mesh's triangles, with the triangle's normal.
class Triangle_distance {
 public:
  explicit Triangle_distance(const Triangle_mesh& mesh) {
    for (const auto& t : mesh.triangles) {
      const Epick::Triangle_3 triangle(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
      if (triangle.is_degenerate()) continue;  // no area, no surface; CGAL's distance needs a plane
      triangles_.push_back(triangle);
      const Vector n = CGAL::cross_product(triangle[1] - triangle[0], triangle[2] - triangle[0]);
      normals_.push_back(n / std::sqrt(n.squared_length()));
    }
    if (triangles_.empty()) throw Error("the mesh has no triangle with an area");
    tree_.insert(triangles_.begin(), triangles_.end());
    tree_.build();
    tree_.accelerate_distance_queries();  // builds the search structure now: queries are then thread-safe
  }
  std::pair<double, Vector> operator()(const Point& p) const {
    const auto [closest, id] = tree_.closest_point_and_primitive(p);
    return {std::sqrt(CGAL::squared_distance(p, closest)), normals_[std::size_t(id - triangles_.begin())]};
  }

 private:
  using Iterator = std::vector<Epick::Triangle_3>::const_iterator;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Epick, CGAL::AABB_triangle_primitive<Epick, Iterator>>>;
  std::vector<Epick::Triangle_3> triangles_;
  std::vector<Vector> normals_;
  Tree tree_;
};

// Closest samples of a point set, with their normal.
class Sample_distance {
 public:
  explicit Sample_distance(const Point_cloud& samples) : samples_(samples), index_(samples.points) {}
  std::pair<double, Vector> operator()(const Point& p) const {
    const std::size_t i = index_.nearest(p);
    return {std::sqrt(CGAL::squared_distance(p, samples_.points[i])), samples_.normals[i]};
  }

 private:
  const Point_cloud& samples_;
  Point_index index_;
};

}  // namespace

Surface_metrics compare_meshes(const Triangle_mesh& reconstruction, const Triangle_mesh& reference,
                               const Metric_options& options) {
  options.validate();
  const double size = longest_side(reference);
  const Point_cloud on_reconstruction = samples_of(reconstruction, options, options.seed, "reconstruction");
  const Point_cloud on_reference = samples_of(reference, options, options.seed + 1, "reference");
  const Triangle_distance to_reference(reference), to_reconstruction(reconstruction);
  const std::vector<double> taus = thresholds(options, size);
  return combine("point-to-triangle", options, size, measure(on_reconstruction, to_reference, taus, options.threads),
                 measure(on_reference, to_reconstruction, taus, options.threads));
}

Point_set_distance point_set_distance(const Point_cloud& points, const Triangle_mesh& reference, int threads) {
  if (points.size() == 0) throw Error("no points to measure");
  const Triangle_distance to_reference(reference);
  const std::size_t n = points.size();
  std::vector<double> distance(n), cosine(n, 0);
#pragma omp parallel for schedule(dynamic, 1024) num_threads(team_size(threads))
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(n); ++i) {
    const auto [d, normal] = to_reference(points.points[std::size_t(i)]);
    distance[std::size_t(i)] = d;
    if (points.has_normals()) cosine[std::size_t(i)] = points.normals[std::size_t(i)] * normal;
  }
  Point_set_distance r;
  r.points = n;
  double sum = 0, sum_squares = 0, angles = 0, signed_cosines = 0;  // in order: the same on any team
  for (std::size_t i = 0; i < n; ++i) {
    sum += distance[i], sum_squares += distance[i] * distance[i];
    r.max = std::max(r.max, distance[i]);
    if (!points.has_normals()) continue;
    angles += std::acos(std::min(1.0, std::abs(cosine[i]))) * 180 / 3.14159265358979323846;
    signed_cosines += cosine[i];
  }
  r.mean = sum / double(n);
  r.rms = std::sqrt(sum_squares / double(n));
  if (points.has_normals()) r.mean_normal_angle = angles / double(n), r.oriented_normal_consistency = signed_cosines / double(n);
  return r;
}

Surface_metrics sampling_floor(const Triangle_mesh& reference, const Metric_options& options) {
  options.validate();
  const double size = longest_side(reference);
  const Point_cloud first = samples_of(reference, options, options.seed + 2, "reference");
  const Point_cloud second = samples_of(reference, options, options.seed + 3, "reference");
  const Sample_distance to_first(first), to_second(second);
  const std::vector<double> taus = thresholds(options, size);
  return combine("point-to-point", options, size, measure(second, to_first, taus, options.threads),
                 measure(first, to_second, taus, options.threads));
}

std::size_t count_self_intersections(const Triangle_mesh& mesh) {
  namespace PMP = CGAL::Polygon_mesh_processing;
  std::vector<Point> points = mesh.vertices;
  std::vector<std::vector<std::size_t>> faces;
  for (const auto& t : mesh.triangles)
    if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) faces.push_back({t[0], t[1], t[2]});
  if (faces.empty()) return 0;
  // Non-manifold or inconsistently oriented soups get their vertices split
  // until they form a valid halfedge mesh; the geometry is unchanged.
  PMP::orient_polygon_soup(points, faces);
  CGAL::Surface_mesh<Point> surface;
  PMP::polygon_soup_to_polygon_mesh(points, faces, surface);
  using Face = CGAL::Surface_mesh<Point>::Face_index;
  std::vector<std::pair<Face, Face>> pairs;
  PMP::self_intersections(surface, std::back_inserter(pairs));
  return pairs.size();
}

std::string Surface_metrics::to_json(int indent) const {
  const std::string pad(std::size_t(indent), ' ');
  std::ostringstream s;
  s.precision(8);
  auto one_way = [&](const char* name, const One_way_distance& d) {
    s << pad << "  \"" << name << "\": {\"mean\": " << d.mean << ", \"rms\": " << d.rms << ", \"max\": " << d.max
      << ", \"normal_consistency\": " << d.normal_consistency
      << ", \"oriented_normal_consistency\": " << d.oriented_normal_consistency << "},\n";
  };
  s << "{\n" << pad << "  \"distance\": \"" << distance << "\",\n" << pad << "  \"samples\": " << samples << ",\n"
    << pad << "  \"reference_size\": " << reference_size << ",\n";
  one_way("accuracy", accuracy);
  one_way("completeness", completeness);
  s << pad << "  \"chamfer_l1\": " << chamfer_l1 << ",\n" << pad << "  \"chamfer_l2\": " << chamfer_l2 << ",\n"
    << pad << "  \"hausdorff\": " << hausdorff << ",\n" << pad << "  \"normal_consistency\": " << normal_consistency
    << ",\n" << pad << "  \"f_score\": [";
  for (std::size_t i = 0; i < f_scores.size(); ++i) {
    const F_score& f = f_scores[i];
    s << (i ? ",\n" : "\n") << pad << "    {\"fraction\": " << f.fraction << ", \"tau\": " << f.tau
      << ", \"precision\": " << f.precision << ", \"recall\": " << f.recall << ", \"f\": " << f.f << "}";
  }
  s << "\n" << pad << "  ]\n" << pad << "}";
  return s.str();
}

}  // namespace mlsurf
