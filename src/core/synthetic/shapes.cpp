#include <mlsurf/error.h>
#include <mlsurf/shapes.h>

#include <cmath>
#include <random>

namespace mlsurf {

namespace {

constexpr double pi = 3.14159265358979323846;

Vector random_direction(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double z = 2 * uniform(rng) - 1, phi = 2 * pi * uniform(rng), s = std::sqrt(std::max(0.0, 1 - z * z));
  return Vector(s * std::cos(phi), s * std::sin(phi), z);
}

class Sphere final : public Analytic_shape {
 public:
  explicit Sphere(double r) : r_(r) {}
  std::string name() const override { return "sphere"; }
  double signed_distance(const Point& x) const override { return std::sqrt((x - CGAL::ORIGIN).squared_length()) - r_; }
  int genus() const override { return 0; }
  CGAL::Bbox_3 bbox() const override { return {-r_, -r_, -r_, r_, r_, r_}; }
  void sample(std::mt19937_64& rng, Point& p, Vector& n) const override {
    n = random_direction(rng);
    p = CGAL::ORIGIN + r_ * n;
  }

 private:
  double r_;
};

class Torus final : public Analytic_shape {
 public:
  Torus(double major, double minor) : R_(major), r_(minor) {}
  std::string name() const override { return "torus"; }
  double signed_distance(const Point& x) const override {
    const double q = std::sqrt(x.x() * x.x() + x.y() * x.y()) - R_;
    return std::sqrt(q * q + x.z() * x.z()) - r_;
  }
  int genus() const override { return 1; }
  CGAL::Bbox_3 bbox() const override { const double e = R_ + r_; return {-e, -e, -r_, e, e, r_}; }
  void sample(std::mt19937_64& rng, Point& p, Vector& n) const override {
    // The area element is ∝ R + r cos v: draw v by rejection against it.
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    double v = 0;
    do v = 2 * pi * uniform(rng);
    while (uniform(rng) * (R_ + r_) > R_ + r_ * std::cos(v));
    const double u = 2 * pi * uniform(rng);
    n = Vector(std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v));
    p = Point((R_ + r_ * std::cos(v)) * std::cos(u), (R_ + r_ * std::cos(v)) * std::sin(u), r_ * std::sin(v));
  }

 private:
  double R_, r_;
};

class Box final : public Analytic_shape {
 public:
  Box(double hx, double hy, double hz) : h_{hx, hy, hz} {}
  std::string name() const override { return "box"; }
  double signed_distance(const Point& x) const override {
    double q[3], outside = 0;
    for (int k = 0; k < 3; ++k) {
      q[k] = std::abs(x[k]) - h_[k];
      outside += CGAL::square(std::max(q[k], 0.0));
    }
    return std::sqrt(outside) + std::min(std::max(q[0], std::max(q[1], q[2])), 0.0);
  }
  int genus() const override { return 0; }
  CGAL::Bbox_3 bbox() const override { return {-h_[0], -h_[1], -h_[2], h_[0], h_[1], h_[2]}; }
  void sample(std::mt19937_64& rng, Point& p, Vector& n) const override {
    // Pick a face pair by area, then a side, then a uniform point on it.
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    const double a = uniform(rng), b = uniform(rng), c = uniform(rng);
    const double area[3] = {h_[1] * h_[2], h_[0] * h_[2], h_[0] * h_[1]};
    const double total = area[0] + area[1] + area[2];
    double pick = a * total;
    int axis = 0;
    while (axis < 2 && pick >= area[axis]) pick -= area[axis++];
    const double side = (pick / area[axis]) < 0.5 ? -1.0 : 1.0;
    double x[3];
    const int i = (axis + 1) % 3, j = (axis + 2) % 3;
    x[axis] = side * h_[axis];
    x[i] = (2 * b - 1) * h_[i];
    x[j] = (2 * c - 1) * h_[j];
    double nv[3] = {0, 0, 0};
    nv[axis] = side;
    p = Point(x[0], x[1], x[2]);
    n = Vector(nv[0], nv[1], nv[2]);
  }

 private:
  double h_[3];
};

}  // namespace

std::unique_ptr<Analytic_shape> make_sphere(double radius) { return std::make_unique<Sphere>(radius); }
std::unique_ptr<Analytic_shape> make_torus(double major, double minor) { return std::make_unique<Torus>(major, minor); }
std::unique_ptr<Analytic_shape> make_box(double hx, double hy, double hz) { return std::make_unique<Box>(hx, hy, hz); }

std::unique_ptr<Analytic_shape> make_shape(const std::string& name) {
  if (name == "sphere") return make_sphere();
  if (name == "torus") return make_torus();
  if (name == "box") return make_box();
  throw Error("unknown built-in shape '" + name + "'; use sphere, torus or box");
}

Point_cloud sample_shape(const Analytic_shape& shape, const Sample_options& options) {
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const CGAL::Bbox_3 b = shape.bbox();
  const double diagonal = std::sqrt(CGAL::square(b.xmax() - b.xmin()) + CGAL::square(b.ymax() - b.ymin()) +
                                    CGAL::square(b.zmax() - b.zmin()));
  Point_cloud cloud;
  cloud.points.reserve(options.count);
  cloud.normals.reserve(options.count);
  for (std::size_t i = 0; i < options.count; ++i) {
    Point p;
    Vector n;
    shape.sample(rng, p, n);
    if (options.noise > 0) {
      const double sigma = options.noise * diagonal;
      p = p + Vector(sigma * gauss(rng), sigma * gauss(rng), sigma * gauss(rng));
    }
    if (options.outlier_fraction > 0 && uniform(rng) < options.outlier_fraction) {
      const double pad = 0.1 * diagonal;
      p = Point(b.xmin() - pad + uniform(rng) * (b.xmax() - b.xmin() + 2 * pad),
                  b.ymin() - pad + uniform(rng) * (b.ymax() - b.ymin() + 2 * pad),
                  b.zmin() - pad + uniform(rng) * (b.zmax() - b.zmin() + 2 * pad));
      n = random_direction(rng);
    }
    cloud.points.push_back(p);
    cloud.normals.push_back(n);
  }
  return cloud;
}

}  // namespace mlsurf
