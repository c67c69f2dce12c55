#include <mlsurf/error.h>
#include <mlsurf/normals.h>
#include <mlsurf/point_index.h>
#include <mlsurf/projection.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace mlsurf {

Smoothing smooth_point_set(const Point_cloud& cloud, const Projection_options& options, bool keep_normals) {
  const Mls_projection projection(cloud, options);
  const std::vector<Projected_point> moved = projection.project(cloud.points);
  Smoothing result;
  result.radius = projection.radius();
  result.support_trials = projection.support_trials();
  Point_cloud& out = result.cloud;
  out.points.resize(cloud.size());
  out.normals.resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Projected_point& p = moved[i];
    const Vector original = cloud.has_normals() ? cloud.normals[i] : Vector(0, 0, 0);
    result.unsupported += !p.supported;
    out.points[i] = p.supported ? p.point : cloud.points[i];
    if (keep_normals || !p.supported) {
      out.normals[i] = original;
    } else {
      // The projection's normal, on the input's side where it has one.
      out.normals[i] = p.normal * original < 0 ? -p.normal : p.normal;
    }
  }
  if (keep_normals && !cloud.has_normals()) out.normals.clear();
  if (!cloud.has_normals() && !keep_normals) orient_normals(out.points, out.normals);
  return result;
}

namespace {

// A cell of a uniform grid as one key (21 bits per axis, offset so that
// negative indices sort in order).
std::uint64_t key_of(long i, long j, long k) {
  const long o = 1L << 20;
  return (std::uint64_t(i + o) << 42) | (std::uint64_t(j + o) << 21) | std::uint64_t(k + o);
}

}  // namespace

Resampling resample_point_set(const Point_cloud& cloud, const Resampling_target& target,
                              const Projection_options& options) {
  if (target.spacing == 0 ? target.count == 0 : !(target.spacing > 0) || !std::isfinite(target.spacing))
    throw Error("the resampling needs a positive spacing or count");
  const Mls_projection projection(cloud, options);
  // The input's own points on the surface, with their normals.
  const std::vector<Projected_point> on_surface = projection.project(cloud.points);
  std::vector<const Projected_point*> sources;
  for (const Projected_point& p : on_surface)
    if (p.supported) sources.push_back(&p);
  if (sources.empty()) throw Error("no point of the input could be projected: too few neighbours in support");
  std::vector<Point> source_points;
  for (const Projected_point* p : sources) source_points.push_back(p->point);
  const Point_index source_index(source_points);
  const double source_spacing = mean_spacing(source_index);
  double spacing = target.spacing;
  if (spacing == 0) {
    if (source_points.size() < 9) throw Error("the resampling to a count needs at least 9 points");
    double area = 0;
    for (double r : kth_neighbour_distances(source_index, 8)) area += 3.14159265358979323846 * r * r / 8;
    spacing = std::sqrt(0.67 * area / double(target.count));
  }

  // Candidates on each source's tangent plane, on a square pattern of half
  // the spacing within the source's reach (about its share of the surface),
  // so that between them they cover the surface however sparse the input.
  const double pitch = spacing / 3, reach = std::max(spacing / 2, source_spacing);
  const long span = long(std::floor(reach / pitch));
  const double per_source = std::pow(2.0 * double(span) + 1, 2);
  if (double(sources.size()) * per_source > 2e8)
    throw Error("the resampling spacing is too small for this cloud (over 2e8 candidates); "
                "give a larger --spacing or a smaller --upsample");
  struct Candidate {
    std::uint64_t key;  // its cell of side `pitch`: the order the thinning takes them in
    Point point;
  };
  std::vector<Candidate> candidates;
  candidates.reserve(std::size_t(double(sources.size()) * per_source));
  const auto key = [&](const Point& p) {
    return key_of(long(std::floor(p.x() / pitch)), long(std::floor(p.y() / pitch)), long(std::floor(p.z() / pitch)));
  };
  for (const Projected_point* source : sources) {
    const Vector n = source->normal;
    // A tangent frame: n × (the axis least aligned with n), and n × that.
    const Vector axis = std::abs(n.x()) < 0.6 ? Vector(1, 0, 0) : std::abs(n.y()) < 0.6 ? Vector(0, 1, 0) : Vector(0, 0, 1);
    Vector e1 = CGAL::cross_product(n, axis);
    e1 = e1 / std::sqrt(e1.squared_length());
    const Vector e2 = CGAL::cross_product(n, e1);
    for (long i = -span; i <= span; ++i)
      for (long j = -span; j <= span; ++j) {
        const double a = double(i) * pitch, b = double(j) * pitch;
        if (a * a + b * b > reach * reach) continue;
        const Point c = source->point + a * e1 + b * e2;
        candidates.push_back({key(c), c});
      }
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& x, const Candidate& y) { return x.key < y.key; });

  // Poisson-disk thinning in that order: keep a candidate when none kept is
  // nearer than the minimum distance; then the kept ones onto the surface.
  const double min_distance = 0.85 * spacing;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells;
  std::vector<Point> kept;
  const auto cell = [&](const Point& p) {
    return std::array<long, 3>{long(std::floor(p.x() / min_distance)), long(std::floor(p.y() / min_distance)),
                               long(std::floor(p.z() / min_distance))};
  };
  for (const Candidate& candidate : candidates) {
    const Point& p = candidate.point;
    const std::array<long, 3> c = cell(p);
    bool free = true;
    for (long i = c[0] - 1; i <= c[0] + 1 && free; ++i)
      for (long j = c[1] - 1; j <= c[1] + 1 && free; ++j)
        for (long k = c[2] - 1; k <= c[2] + 1 && free; ++k) {
          const auto found = cells.find(key_of(i, j, k));
          if (found == cells.end()) continue;
          for (std::uint32_t q : found->second)
            if ((kept[q] - p).squared_length() < min_distance * min_distance) {
              free = false;
              break;
            }
        }
    if (!free) continue;
    cells[key_of(c[0], c[1], c[2])].push_back(std::uint32_t(kept.size()));
    kept.push_back(p);
  }
  Resampling result;
  result.spacing = spacing;
  result.candidates = candidates.size();
  for (const Projected_point& p : projection.project(kept)) {
    if (!p.supported) continue;
    result.cloud.points.push_back(p.point);
    result.cloud.normals.push_back(p.normal);
  }
  if (!cloud.has_normals()) orient_normals(result.cloud.points, result.cloud.normals);
  return result;
}

}  // namespace mlsurf
