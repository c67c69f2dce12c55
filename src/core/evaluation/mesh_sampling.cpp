#include <mlsurf/error.h>
#include <mlsurf/mesh_sampling.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace mlsurf {

void Mesh_sample_options::validate() const {
  auto fraction = [](double v) { return v >= 0 && v <= 1; };
  if (count == 0 || count > 500000000) throw Error("the sample count must be in 1..5e8");
  if (!(noise >= 0) || !std::isfinite(noise)) throw Error("noise must be zero or positive");
  if (!fraction(outlier_fraction) || !fraction(flipped_fraction)) throw Error("fractions must lie in [0, 1]");
  if (!(nonuniform >= 0 && nonuniform < 1)) throw Error("nonuniform must lie in [0, 1)");
  if (holes < 0 || holes > 100000) throw Error("the hole count must be in 0..100000");
  if (!(hole_radius > 0 && hole_radius < 1)) throw Error("the hole radius must lie in (0, 1) × diagonal");
  if (!(normal_noise >= 0 && normal_noise <= 180)) throw Error("normal noise is an angle in [0, 180] degrees");
}

Point_cloud sample_mesh(const Triangle_mesh& mesh, const Mesh_sample_options& options) {
  options.validate();
  std::vector<double> cumulative;
  cumulative.reserve(mesh.triangles.size());
  double area = 0;
  for (const auto& t : mesh.triangles) {
    area += 0.5 * std::sqrt(CGAL::cross_product(mesh.vertices[t[1]] - mesh.vertices[t[0]],
                                                mesh.vertices[t[2]] - mesh.vertices[t[0]]).squared_length());
    cumulative.push_back(area);
  }
  if (!(area > 0)) throw Error("the mesh has no area to sample");
  const CGAL::Bbox_3 box = CGAL::bbox_3(mesh.vertices.begin(), mesh.vertices.end());
  const double lo[3] = {box.xmin(), box.ymin(), box.zmin()}, hi[3] = {box.xmax(), box.ymax(), box.zmax()};
  const double diagonal = std::sqrt(CGAL::square(hi[0] - lo[0]) + CGAL::square(hi[1] - lo[1]) + CGAL::square(hi[2] - lo[2]));
  int longest = 0;
  for (int a = 1; a < 3; ++a)
    if (hi[a] - lo[a] > hi[longest] - lo[longest]) longest = a;

  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  auto surface_point = [&](Point& p, Vector& n) {
    const double pick = uniform(rng) * area;
    const std::size_t f = std::size_t(std::lower_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin());
    const auto& t = mesh.triangles[std::min(f, mesh.triangles.size() - 1)];
    const double r1 = std::sqrt(uniform(rng)), r2 = uniform(rng);  // uniform in the triangle
    const Point &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    p = a + (r1 * (1 - r2)) * (b - a) + (r1 * r2) * (c - a);
    n = CGAL::cross_product(b - a, c - a);
    n = n / std::sqrt(n.squared_length());
  };
  std::vector<Point> hole_centres;
  for (int h = 0; h < options.holes; ++h) {
    Point p;
    Vector n;
    surface_point(p, n);
    hole_centres.push_back(p);
  }
  const double hole_r2 = CGAL::square(options.hole_radius * diagonal);

  Point_cloud cloud;
  cloud.points.reserve(options.count);
  cloud.normals.reserve(options.count);
  // Rejection keeps the draw simple; the bound stops a hole that covers the
  // whole mesh from looping forever.
  const std::size_t max_attempts = 100 * options.count + 1000;
  for (std::size_t attempt = 0; cloud.size() < options.count && attempt < max_attempts; ++attempt) {
    Point p;
    Vector n;
    surface_point(p, n);
    if (options.nonuniform > 0) {
      const double t = (p[longest] - lo[longest]) / (hi[longest] - lo[longest]);
      if (uniform(rng) > 1 - options.nonuniform * t) continue;
    }
    bool in_hole = false;
    for (const Point& c : hole_centres) in_hole |= CGAL::squared_distance(c, p) < hole_r2;
    if (in_hole) continue;
    cloud.points.push_back(p);
    cloud.normals.push_back(n);
  }
  if (cloud.size() < options.count)
    throw Error("the holes cover nearly all of the mesh; use fewer or smaller holes");

  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (options.noise > 0) {
      const double s = options.noise * diagonal;
      cloud.points[i] = cloud.points[i] + Vector(s * gauss(rng), s * gauss(rng), s * gauss(rng));
    }
    if (options.normal_noise > 0) {
      const double s = options.normal_noise * 3.14159265358979323846 / 180;
      Vector n = cloud.normals[i] + Vector(s * gauss(rng), s * gauss(rng), s * gauss(rng));
      cloud.normals[i] = n / std::sqrt(n.squared_length());
    }
    if (options.flipped_fraction > 0 && uniform(rng) < options.flipped_fraction) cloud.normals[i] = -cloud.normals[i];
    if (options.outlier_fraction > 0 && uniform(rng) < options.outlier_fraction) {
      double q[3];
      for (int a = 0; a < 3; ++a) q[a] = lo[a] - 0.1 * diagonal + uniform(rng) * (hi[a] - lo[a] + 0.2 * diagonal);
      cloud.points[i] = Point(q[0], q[1], q[2]);
      const Vector n(gauss(rng), gauss(rng), gauss(rng));
      cloud.normals[i] = n / std::sqrt(std::max(n.squared_length(), 1e-300));
    }
  }
  return cloud;
}

}  // namespace mlsurf
