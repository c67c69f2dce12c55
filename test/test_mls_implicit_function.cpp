// MLS implicit functions: exact reproduction, accuracy, signs, gradients, threads.
#include <mlsurf/error.h>
#include <mlsurf/mls_implicit_function.h>
#include <mlsurf/shapes.h>

#include "test_support.h"

#include <cmath>
#include <algorithm>
#include <cstring>
#include <limits>
#include <random>

using namespace mlsurf;

namespace {

using Method = Mls_options::Method;

Mls_options options(Method method, int degree) {
  Mls_options o;
  o.method = method;
  o.degree = degree;
  return o;
}

// A polynomial of the given degree with all its terms (xy, xz, yz included).
double polynomial(int degree, const Point& p, Vector* gradient = nullptr) {
  const double x = p.x(), y = p.y(), z = p.z();
  double v = 0.3, gx = 0, gy = 0, gz = 0;
  if (degree >= 1) v += 1.1 * x - 0.7 * y + 0.4 * z, gx += 1.1, gy -= 0.7, gz += 0.4;
  if (degree >= 2) {
    v += 0.5 * x * x - 0.2 * y * y + 0.9 * z * z + 0.3 * x * y - 0.6 * x * z + 0.25 * y * z;
    gx += x + 0.3 * y - 0.6 * z, gy += -0.4 * y + 0.3 * x + 0.25 * z, gz += 1.8 * z - 0.6 * x + 0.25 * y;
  }
  if (gradient) *gradient = Vector(gx, gy, gz);
  return v;
}

std::vector<Point> random_points(std::size_t n, double half, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-half, half);
  std::vector<Point> p;
  for (std::size_t i = 0; i < n; ++i) p.emplace_back(u(rng), u(rng), u(rng));
  return p;
}

std::vector<Point> surface_points(const Analytic_shape& shape, std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::vector<Point> points;
  for (std::size_t i = 0; i < n; ++i) {
    Point p;
    Vector normal;
    shape.sample(rng, p, normal);
    points.push_back(p);
  }
  return points;
}

}  // namespace

TEST(MlsImplicitFunction, ConstraintMlsReproducesPolynomialsOfItsDegree) {
  const Point_cloud cloud = sample_shape(*make_sphere(2.0), {2000, 1});  // gives the far field only
  Constraint_set set;
  set.positions = random_points(6000, 1.0, 2);
  for (int degree = 0; degree <= 2; ++degree) {
    set.values.clear();
    for (const Point& c : set.positions) set.values.push_back(polynomial(degree, c));
    set.sources.assign(set.size(), 0);
    set.kinds.assign(set.size(), Constraint_set::Kind::surface);
    Mls_options o = options(Method::constraint, degree);
    o.far_field_weight = 0;  // the textbook fit,
    o.cap_holes = false;     // with no winding-number cap: these values are not the sphere's
    o.radius = Relative_length{Relative_length::Unit::absolute, 0.4};
    const Mls_implicit_function_3 f(cloud, set, o);
    for (const Point& x : random_points(200, 0.6, 3)) {
      Vector expected_gradient, gradient;
      const double expected = polynomial(degree, x, &expected_gradient);
      const double value = f.value_and_gradient(x, &gradient);
      EXPECT_NEAR(value, expected, 1e-9 * (1 + std::abs(expected))) << "degree " << degree;
      EXPECT_NEAR(std::sqrt((gradient - expected_gradient).squared_length()), 0, 1e-8) << "degree " << degree;
    }
  }
}

TEST(MlsImplicitFunction, SmallValuesOnTheTrueSurface) {
  // |f| on the exact surface, in units of the sample's mean spacing.
  for (const auto& shape : {make_sphere(), make_torus()})
    for (Method method : {Method::constraint, Method::normal})
      for (int degree = 0; degree <= 2; ++degree) {
        const Point_cloud cloud = sample_shape(*shape, {20000, 5});
        const Mls_implicit_function_3 f(cloud, options(method, degree));
        double sum = 0, worst = 0;
        const auto probes = surface_points(*shape, 2000, 6);
        for (const Point& p : probes) {
          const double v = std::abs(f(p)) / f.mean_spacing();
          sum += v, worst = std::max(worst, v);
        }
        const double mean = sum / double(probes.size());
        // Constraint MLS below degree 2 cannot bend with the surface inside its
        // (large, 10-spacing) support and is off by a tenth of the spacing;
        // degree 2, and normal MLS from degree 1 (its right-hand sides carry the
        // tangent planes), follow curvature and are on average thirty times
        // closer; their worst case is where a gap in the sample lets the
        // far-field prior in.
        const bool follows_curvature = degree == 2 || (method == Method::normal && degree >= 1);
        const double mean_bound = follows_curvature ? 0.005 : 0.15, max_bound = follows_curvature ? 0.15 : 0.3;
        EXPECT_LT(mean, mean_bound) << shape->name() << " " << Mls_options::method_name(method) << " " << degree;
        EXPECT_LT(worst, max_bound) << shape->name() << " " << Mls_options::method_name(method) << " " << degree;
      }
}

TEST(MlsImplicitFunction, SignsRightFarFromTheSurface) {
  for (const auto& shape : {make_sphere(), make_torus()})
    for (Method method : {Method::constraint, Method::normal})
      for (int degree = 0; degree <= 2; ++degree) {
        const Point_cloud cloud = sample_shape(*shape, {8000, 7});
        const Mls_implicit_function_3 f(cloud, options(method, degree));
        const double h = f.radius(), reach = 1.6 + 6 * h;
        std::size_t checked = 0, wrong = 0;
        const int n = 40;
        for (int i = 0; i <= n; ++i)
          for (int j = 0; j <= n; ++j)
            for (int k = 0; k <= n; ++k) {
              const Point x(-reach + 2 * reach * i / n, -reach + 2 * reach * j / n, -reach + 2 * reach * k / n);
              const double d = shape->signed_distance(x);
              if (std::abs(d) <= 2 * h) continue;
              ++checked;
              wrong += (f(x) < 0) != (d < 0);
            }
        EXPECT_GT(checked, 1000u);
        EXPECT_EQ(wrong, 0u) << shape->name() << " " << Mls_options::method_name(method) << " " << degree;
      }
}

TEST(MlsImplicitFunction, GradientMatchesCentralDifferences) {
  const auto shape = make_torus();
  const Point_cloud cloud = sample_shape(*shape, {10000, 8});
  for (Method method : {Method::constraint, Method::normal})
    for (int degree = 0; degree <= 2; ++degree)
      for (auto weight : {Weight_function::Kind::wendland, Weight_function::Kind::gaussian}) {
        Mls_options o = options(method, degree);
        o.weight.kind = weight;
        o.radius.value = weight == Weight_function::Kind::gaussian ? 3.0 : 8.0;
        const Mls_implicit_function_3 f(cloud, o);
        std::mt19937 rng(9);
        std::uniform_real_distribution<double> offset(-0.1, 0.1);
        // Step 1e-4·h. At 1e-5·h rounding in f dominates the difference
        // quotient of the degree-2 normal fit, whose normal equations are the
        // worst conditioned (at one probe it wanders by 1e-4 from the
        // gradient at 1e-5·h, by 3e-4 at 1e-6·h); at 1e-3·h another probe
        // is already 1e-4 off (f is only C² where sites cross the support).
        const double e = 1e-4 * f.radius();
        for (const Point& p : surface_points(*shape, 40, 10)) {
          // Near the surface, within the full support, where f is smooth.
          const Point x = p + f.radius() * Vector(offset(rng), offset(rng), offset(rng));
          Vector g;
          f.value_and_gradient(x, &g);
          for (int a = 0; a < 3; ++a) {
            Vector step(a == 0 ? e : 0, a == 1 ? e : 0, a == 2 ? e : 0);
            const double numeric = (f(x + step) - f(x - step)) / (2 * e);
            EXPECT_NEAR(g[a], numeric, 1e-4 * std::max(1.0, std::abs(numeric)))
                << Mls_options::method_name(method) << " degree " << degree << " axis " << a;
          }
        }
      }
}

TEST(MlsImplicitFunction, ThreadsAndClustersAreBitIdentical) {
  const Point_cloud cloud = sample_shape(*make_torus(), {20000, 11});
  const Mls_implicit_function_3 f(cloud);
  const std::vector<Point> xs = random_points(100000, 1.5, 12);
  std::vector<double> one, two;
  f.evaluate(xs, one, 1);
  f.evaluate(xs, two, 2);
  ASSERT_EQ(one.size(), xs.size());
  EXPECT_EQ(0, std::memcmp(one.data(), two.data(), one.size() * sizeof(double)));
  // A cluster (one neighbour gather for many points) gives the same values.
  std::vector<Point> cluster;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) cluster.push_back(Point(1.4 + 0.01 * i, 0.01 * j, 0.02));
  std::vector<double> clustered(cluster.size());
  f.evaluate_cluster(cluster.data(), cluster.size(), clustered.data());
  for (std::size_t i = 0; i < cluster.size(); ++i) EXPECT_EQ(clustered[i], f(cluster[i]));
}

TEST(MlsImplicitFunction, BruteForceNeighbourSearchGivesTheSameFunction) {
  // Neighbours are summed in index order however they are found, so the
  // viewer's brute-force mode changes the speed, never a bit of f.
  const Point_cloud cloud = sample_shape(*make_torus(), {3000, 13});
  for (Mls_options::Method method : {Mls_options::Method::constraint, Mls_options::Method::rimls}) {
    Mls_options options;
    options.method = method;
    const Mls_implicit_function_3 tree(cloud, options);
    options.neighbour_search = Point_index::Search::brute_force;
    const Mls_implicit_function_3 scan(cloud, options);
    ASSERT_EQ(tree.site_count(), scan.site_count());
    for (const Point& x : random_points(300, 1.5, 14)) EXPECT_EQ(tree(x), scan(x)) << Mls_options::method_name(method);
  }
}

TEST(MlsImplicitFunction, ContinuousAcrossTheEdgeOfTheSupport) {
  // Walk out of the sphere along a ray, through the band's edge into the far field.
  const Point_cloud cloud = sample_shape(*make_sphere(), {5000, 13});
  const Mls_implicit_function_3 f(cloud);
  const Vector direction = Vector(0.3, 0.5, 0.81) / std::sqrt(0.09 + 0.25 + 0.6561);
  const double step = f.radius() / 400;
  double previous = f(CGAL::ORIGIN + 1.0 * direction), largest_jump = 0;
  for (double t = 1.0 + step; t < 1.0 + 3 * f.support_radius(); t += step) {
    const double value = f(CGAL::ORIGIN + t * direction);
    largest_jump = std::max(largest_jump, std::abs(value - previous));
    EXPECT_GT(value, 0);
    previous = value;
  }
  // A continuous f with slope ≈ 1 moves about `step` per step; a jump (the
  // classic far-field constant, or a hard switch) moves far more.
  EXPECT_LT(largest_jump, 20 * step);
}

TEST(MlsImplicitFunction, RefusesBadInput) {
  Point_cloud no_normals = sample_shape(*make_sphere(), {100, 1});
  no_normals.normals.clear();
  EXPECT_THROW(Mls_implicit_function_3{no_normals}, Error);
  Mls_options bad;
  bad.degree = 3;
  EXPECT_THROW(Mls_implicit_function_3(sample_shape(*make_sphere(), {100, 1}), bad), Error);
  Point_cloud flat;
  for (int i = 0; i < 100; ++i) flat.points.emplace_back(i % 10, i / 10, 0), flat.normals.emplace_back(0, 0, 1);
  EXPECT_THROW(Mls_implicit_function_3{flat}, Error);
}

TEST(MlsImplicitFunction, InitialEpsilonStaysWithinHalfTheRadius) {
  // At 2 spacings, h/2 is below 1% of the diagonal: the offsets start at
  // h/2, inside the support of the fits around their point.
  const Point_cloud cloud = sample_shape(*make_torus(), {20000, 15});
  Mls_options options;
  options.radius = Relative_length{Relative_length::Unit::spacing, 2.0};
  const Mls_implicit_function_3 bounded(cloud, options);
  const double diagonal_epsilon = 0.01 * bounded.diagonal();
  ASSERT_LT(0.5 * bounded.radius(), diagonal_epsilon);
  const auto& eps = bounded.constraints()->epsilons;
  EXPECT_DOUBLE_EQ(*std::max_element(eps.begin(), eps.end()), 0.5 * bounded.radius());
  options.max_epsilon_radius = 0;  // the classic 1% of the diagonal
  const Mls_implicit_function_3 classic(cloud, options);
  const auto& classic_eps = classic.constraints()->epsilons;
  EXPECT_DOUBLE_EQ(*std::max_element(classic_eps.begin(), classic_eps.end()), diagonal_epsilon);
  options.max_epsilon_radius = -1;
  EXPECT_THROW(Mls_implicit_function_3(cloud, options), Error);
}

TEST(MlsImplicitFunction, ConstraintsIndexTheCallersCloud) {
  // The function sorts its input along a Hilbert curve for speed; what it
  // hands back must still name the caller's points: each constraint sits at
  // its source point, or ±ε of that point along the point's normal.
  const Point_cloud cloud = sample_shape(*make_torus(), {3000, 16});
  const Mls_implicit_function_3 f(cloud);
  const Constraint_set& set = *f.constraints();
  ASSERT_EQ(set.epsilons.size(), cloud.size());
  std::vector<int> per_point(cloud.size(), 0);
  for (std::size_t j = 0; j < set.size(); ++j) {
    const std::uint32_t i = set.sources[j];
    ASSERT_LT(i, cloud.size());
    ++per_point[i];
    const double side = set.kinds[j] == Constraint_set::Kind::surface ? 0 : set.kinds[j] == Constraint_set::Kind::outside ? 1 : -1;
    const Point expected = cloud.points[i] + side * set.epsilons[i] * cloud.normals[i];
    EXPECT_LT(std::sqrt(CGAL::squared_distance(set.positions[j], expected)), 1e-12 * f.diagonal()) << j;
    EXPECT_DOUBLE_EQ(set.values[j], side * set.epsilons[i]) << j;
  }
  for (int count : per_point) EXPECT_EQ(count, 3);  // no offset is dropped on a clean torus
}

TEST(MlsImplicitFunction, TheConstraintsHandedBackAreTheOnesFitted) {
  // The fit does not keep its own constraint set: constraints() builds it
  // again. Fitting that set as a given one must reproduce f bit for bit
  // near the data, where the hole cap leaves f alone.
  const Point_cloud cloud = sample_shape(*make_torus(), {3000, 18});
  const Mls_implicit_function_3 f(cloud);
  const Constraint_set& set = *f.constraints();
  EXPECT_EQ(&set, f.constraints());  // built once
  EXPECT_EQ(f.dropped_offsets(), set.dropped_offsets);
  EXPECT_EQ(set.size(), f.site_count());
  const Mls_implicit_function_3 g(cloud, set, Mls_options{});
  for (std::size_t i = 0; i < cloud.size(); i += 7)
    for (double side : {-0.3, 0.0, 0.3}) {
      const Point x = cloud.points[i] + side * set.epsilons[i] * cloud.normals[i];
      EXPECT_EQ(f(x), g(x)) << i << " " << side;
    }
}

TEST(MlsImplicitFunction, RejectsNonFiniteCoordinates) {
  Point_cloud cloud = sample_shape(*make_sphere(), {200, 17});
  cloud.points[7] = Point(0, std::numeric_limits<double>::quiet_NaN(), 0);
  EXPECT_THROW(Mls_implicit_function_3{cloud}, Error);
}

TEST(MlsImplicitFunction, RefusesNormalsThatBreakThePointCloudsRules) {
  Point_cloud c = sample_shape(*make_sphere(), {500, 3});
  Point_cloud fewer = c;
  fewer.normals.pop_back();
  EXPECT_THROW(Mls_implicit_function_3{fewer}, Error) << "one normal fewer than points";
  Point_cloud long_normal = c;
  long_normal.normals[7] = 10 * long_normal.normals[7];
  try {
    Mls_implicit_function_3 f(long_normal);
    ADD_FAILURE() << "a normal of length 10 was used as given";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("normal 7 has length 10"), std::string::npos) << e.what();
  }
  Point_cloud uncounted_zero = c;
  uncounted_zero.normals[3] = CGAL::NULL_VECTOR;  // invalid_normals left at 0
  EXPECT_THROW(Mls_implicit_function_3{uncounted_zero}, Error);
}
