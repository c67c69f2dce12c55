// The virtual scanner: range images by ray casting, then a scanner's defects.
#include <mlsurf/error.h>
#include <mlsurf/virtual_scan.h>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <string>

namespace mlsurf {

namespace {

constexpr double pi = 3.14159265358979323846;

// Counter-based random numbers: a value depends on (seed, stream, index)
// alone, so the scan is the same whatever thread casts which ray.
std::uint64_t mix(std::uint64_t x) {  // SplitMix64's finaliser
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

class Random {
 public:
  Random(std::uint64_t seed, std::uint64_t stream, std::uint64_t index)
      : state_(mix(mix(mix(seed) ^ stream) ^ index)) {}
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double gauss() {  // Box–Muller
    const double u = 1.0 - uniform(), v = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2 * pi * v);
  }
  Vector direction() {  // uniform on the unit sphere
    const double z = 2 * uniform() - 1, phi = 2 * pi * uniform(), r = std::sqrt(std::max(0.0, 1 - z * z));
    return Vector(r * std::cos(phi), r * std::sin(phi), z);
  }

 private:
  std::uint64_t next() { return mix(state_++); }
  std::uint64_t state_;
};

enum Stream : std::uint64_t { ray_noise = 1, registration = 2, outliers = 3 };

Vector unit(const Vector& v) { return v / std::sqrt(v.squared_length()); }

// Rotation of v by `angle` about the unit `axis` (Rodrigues).
Vector rotate(const Vector& v, const Vector& axis, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return c * v + s * CGAL::cross_product(axis, v) + (1 - c) * (axis * v) * axis;
}

// `count` points evenly spread on a sphere (a Fibonacci lattice).
std::vector<Point> fibonacci_cameras(int count, const Point& centre, double radius) {
  std::vector<Point> cameras;
  const double golden = pi * (3 - std::sqrt(5.0));
  for (int i = 0; i < count; ++i) {
    const double z = 1 - (2 * i + 1.0) / count, r = std::sqrt(std::max(0.0, 1 - z * z));
    cameras.push_back(centre + radius * Vector(r * std::cos(golden * i), r * std::sin(golden * i), z));
  }
  return cameras;
}

// One view's range image: a hit point per pixel, or none.
struct Range_image {
  int size = 0;
  std::vector<Point> hits;
  std::vector<Vector> face_normals;
  std::vector<char> valid;
};

// Unit normal of the plane fitted to the pixel's valid 5 × 5 neighbours that
// lie across no depth jump, or a zero vector where fewer than 6 do.
Vector image_normal(const Range_image& image, int i, int j, double jump) {
  const int n = image.size;
  const Point& p = image.hits[std::size_t(j) * n + i];
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> near;
  for (int dj = -2; dj <= 2; ++dj)
    for (int di = -2; di <= 2; ++di) {
      const int a = i + di, b = j + dj;
      if (a < 0 || b < 0 || a >= n || b >= n) continue;
      const std::size_t k = std::size_t(b) * n + a;
      if (!image.valid[k]) continue;
      const Point& q = image.hits[k];
      if (CGAL::squared_distance(p, q) > CGAL::square(jump * std::max(std::abs(di), std::abs(dj)))) continue;
      near.emplace_back(q.x(), q.y(), q.z());
      mean += near.back();
    }
  if (near.size() < 6) return Vector(0, 0, 0);
  mean /= double(near.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& q : near) covariance += (q - mean) * (q - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  const Eigen::Vector3d e = solver.eigenvectors().col(0);
  return Vector(e.x(), e.y(), e.z());
}

}  // namespace

void Scan_options::validate() const {
  if (cameras.empty() && (views < 1 || views > 10000)) throw Error("the view count must be in 1..10000");
  if (!(distance > 0.5) || !std::isfinite(distance))
    throw Error("the camera distance must exceed 0.5 diagonals, so the cameras stand outside the object's box");
  if (resolution < 2 || resolution > 8192) throw Error("the range-image resolution must be in 2..8192 rays per side");
  if (!(noise >= 0 && noise < 0.1)) throw Error("the ray noise must lie in [0, 0.1) × range");
  if (!(max_angle > 0 && max_angle <= 90)) throw Error("the grazing-angle cut must lie in (0, 90] degrees");
  if (!(misregistration >= 0 && misregistration < 0.5)) throw Error("the misregistration must lie in [0, 0.5) × diagonal");
  if (!(outlier_fraction >= 0 && outlier_fraction <= 1)) throw Error("the outlier fraction must lie in [0, 1]");
}

Scan scan_mesh(const Triangle_mesh& mesh, const Scan_options& options) {
  options.validate();
  using Triangle = Epick::Triangle_3;
  std::vector<Triangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    Triangle tri(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
    if (!tri.is_degenerate()) triangles.push_back(tri);
  }
  if (triangles.empty()) throw Error("the mesh has no triangles to scan");
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Epick, CGAL::AABB_triangle_primitive<Epick, std::vector<Triangle>::const_iterator>>>;
  const Tree tree(triangles.cbegin(), triangles.cend());

  const CGAL::Bbox_3 box = tree.bbox();
  const Point centre((box.xmin() + box.xmax()) / 2, (box.ymin() + box.ymax()) / 2, (box.zmin() + box.zmax()) / 2);
  const double diagonal = std::sqrt(CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                                    CGAL::square(box.zmax() - box.zmin()));
  const double sphere = diagonal / 2;  // the box's bounding sphere

  Scan scan;
  scan.cameras = options.cameras.empty() ? fibonacci_cameras(options.views, centre, options.distance * diagonal)
                                         : options.cameras;
  const double cos_max = std::cos(options.max_angle * pi / 180);
  const int n = options.resolution;

  for (std::size_t v = 0; v < scan.cameras.size(); ++v) {
    const Point eye = scan.cameras[v];
    const double range_to_centre = std::sqrt(CGAL::squared_distance(eye, centre));
    if (range_to_centre <= sphere * 1.0001)
      throw Error("camera " + std::to_string(v) + " stands inside the object's bounding sphere; move it farther out");
    const Vector forward = unit(centre - eye);
    const Vector helper = std::abs(forward.z()) < 0.9 ? Vector(0, 0, 1) : Vector(1, 0, 0);
    const Vector right = unit(CGAL::cross_product(forward, helper)), up = CGAL::cross_product(right, forward);
    const double half_width = std::tan(std::asin(sphere / range_to_centre));

    Range_image image;
    image.size = n;
    image.hits.assign(std::size_t(n) * n, Point(0, 0, 0));
    image.face_normals.assign(std::size_t(n) * n, Vector(0, 0, 0));
    image.valid.assign(std::size_t(n) * n, 0);
    std::size_t dropped = 0;
#pragma omp parallel for schedule(dynamic, 4) reduction(+ : dropped)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const std::size_t k = std::size_t(j) * n + i;
        const Vector ray = unit(forward + (((i + 0.5) / n * 2 - 1) * half_width) * right +
                                  (((j + 0.5) / n * 2 - 1) * half_width) * up);
        const auto hit = tree.first_intersection(Epick::Ray_3(eye, ray));
        if (!hit) continue;
        const Point* point = boost::get<Point>(&hit->first);
        if (!point) continue;  // the ray runs inside a triangle's plane: no return
        const Vector normal = unit(hit->second->supporting_plane().orthogonal_vector());
        if (std::abs(normal * ray) < cos_max) {
          ++dropped;
          continue;
        }
        Random random(options.seed, ray_noise, (std::uint64_t(v) << 32) | k);
        const double range = std::sqrt(CGAL::squared_distance(eye, *point));
        image.hits[k] = *point + (options.noise * range * random.gauss()) * ray;
        image.face_normals[k] = normal * ray < 0 ? normal : -normal;  // facing the camera
        image.valid[k] = 1;
      }

    // The view's rigid misregistration, about the box's centre.
    Random motion(options.seed, registration, v);
    const Vector axis = motion.direction(), shift_direction = motion.direction();
    const double angle = options.misregistration * diagonal / 2 / sphere;
    const Vector shift = (options.misregistration * diagonal / 2) * shift_direction;

    // A depth jump: neighbours farther apart than a grazing return's spread
    // (4 footprints per pixel at 75°) lie on different sheets.
    const double footprint = 2 * half_width * range_to_centre / n;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const std::size_t k = std::size_t(j) * n + i;
        if (!image.valid[k]) continue;
        const double range = std::sqrt(CGAL::squared_distance(eye, image.hits[k]));
        Vector normal = image.face_normals[k];
        if (!options.exact_normals) {
          normal = image_normal(image, i, j, 6 * footprint * range / range_to_centre);
          if (normal == CGAL::NULL_VECTOR) continue;  // an isolated return: a scanner drops it too
          if (normal * (eye - image.hits[k]) < 0) normal = -normal;
        }
        const Point moved = centre + rotate(image.hits[k] - centre, axis, angle) + shift;
        scan.cloud.points.push_back(moved);
        scan.cloud.normals.push_back(rotate(normal, axis, angle));
        scan.view.push_back(std::int32_t(v));
      }
    scan.dropped_grazing.push_back(dropped);
  }
  if (scan.cloud.points.empty())
    throw Error("no camera sees the mesh; check the camera positions or raise the resolution");

  if (options.outlier_fraction > 0) {
    const std::size_t count = std::size_t(std::llround(options.outlier_fraction * double(scan.cloud.size())));
    for (std::size_t o = 0; o < count; ++o) {
      Random random(options.seed, outliers, o);
      const double lo[3] = {box.xmin(), box.ymin(), box.zmin()}, hi[3] = {box.xmax(), box.ymax(), box.zmax()};
      double q[3];
      for (int a = 0; a < 3; ++a) q[a] = lo[a] - 0.1 * diagonal + random.uniform() * (hi[a] - lo[a] + 0.2 * diagonal);
      const Point p(q[0], q[1], q[2]);
      const std::size_t v = std::min(scan.cameras.size() - 1, std::size_t(random.uniform() * scan.cameras.size()));
      scan.cloud.points.push_back(p);
      scan.cloud.normals.push_back(unit(scan.cameras[v] - p));
      scan.view.push_back(std::int32_t(v));
    }
  }
  return scan;
}

}  // namespace mlsurf
