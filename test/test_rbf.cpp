// The global RBF: it interpolates its centres, reproduces its polynomial,
// its greedy fit reaches the accuracy with fewer centres than constraints,
// and its meshes lie on the analytic surfaces and are closed; the compactly
// supported RBF interpolates every point.
#include <mlsurf/constraints.h>
#include <mlsurf/error.h>
#include <mlsurf/io.h>
#include <mlsurf/mls_implicit_function.h>
#include <mlsurf/reconstruct.h>
#include <mlsurf/rbf.h>
#include <mlsurf/shapes.h>

#include "test_support.h"

#include <cmath>
#include <random>

using namespace mlsurf;

namespace {

using Kernel = Rbf_options::Kernel;

// The constraints of constraint MLS on `count` samples of `shape`.
Constraint_set constraints_of(const Analytic_shape& shape, std::size_t count, double epsilon) {
  const Point_cloud cloud = sample_shape(shape, {count, 71});
  const Point_index index(cloud.points);
  return build_constraints(cloud, index, epsilon);
}

double largest_residual(const Rbf_interpolant& rbf, const Constraint_set& set) {
  double worst = 0;
  for (std::size_t i = 0; i < set.size(); ++i)
    worst = std::max(worst, std::abs(rbf.value(set.positions[i]) - set.values[i]));
  return worst;
}

Reconstruction reconstruct_rbf(const Point_cloud& cloud) {
  Reconstruction_options o;
  o.mls.method = Mls_options::Method::rbf;
  return reconstruct_surface(cloud, o);
}

}  // namespace

TEST(Rbf, InterpolatesEveryCentreWithEachKernel) {
  const auto sphere = make_sphere();
  const Constraint_set set = constraints_of(*sphere, 150, 0.05);
  ASSERT_LE(set.size(), Rbf_options().initial_centres);  // every constraint a centre
  for (Kernel kernel : {Kernel::biharmonic, Kernel::triharmonic, Kernel::thin_plate}) {
    Rbf_options o;
    o.kernel = kernel;
    const Rbf_interpolant rbf(set.positions, set.values, o, 1, 1);
    EXPECT_EQ(rbf.centre_count(), set.size());
    EXPECT_EQ(rbf.rounds(), 1);
    EXPECT_LT(largest_residual(rbf, set), 1e-9) << Rbf_options::kernel_name(kernel);
    EXPECT_LT(rbf.max_residual(), 1e-9) << Rbf_options::kernel_name(kernel);
  }
}

TEST(Rbf, ReproducesALinearFunction) {
  // Values of a + b·x: the polynomial alone fits them, so λ = 0 and s equals
  // the function everywhere, far from the centres too.
  std::mt19937 rng(72);
  std::uniform_real_distribution<double> u(-2, 2);
  std::vector<Point> positions;
  std::vector<double> values;
  const auto linear = [](const Point& p) { return 0.3 + 1.5 * p.x() - 0.7 * p.y() + 0.2 * p.z(); };
  for (int i = 0; i < 200; ++i) {
    positions.emplace_back(u(rng), u(rng), u(rng));
    values.push_back(linear(positions.back()));
  }
  const Rbf_interpolant rbf(positions, values, {}, 1, 1);
  for (const Point& x : {Point(0, 0, 0), Point(5, -3, 2), Point(-10, 10, 10)}) {
    Vector g;
    EXPECT_NEAR(rbf.value(x, &g), linear(x), 1e-9 * (1 + std::abs(linear(x))));
    EXPECT_NEAR(g.x(), 1.5, 1e-8);
    EXPECT_NEAR(g.y(), -0.7, 1e-8);
    EXPECT_NEAR(g.z(), 0.2, 1e-8);
  }
}

TEST(Rbf, GradientMatchesFiniteDifferences) {
  const auto torus = make_torus();
  const Constraint_set set = constraints_of(*torus, 150, 0.05);
  for (Kernel kernel : {Kernel::biharmonic, Kernel::triharmonic, Kernel::thin_plate}) {
    Rbf_options o;
    o.kernel = kernel;
    const Rbf_interpolant rbf(set.positions, set.values, o, 1, 1);
    const double e = 1e-6;
    for (const Point& x : {Point(1.3, 0.1, 0.05), Point(0.2, -0.9, 0.3), Point(2.5, 1, -1)}) {
      Vector g;
      rbf.value(x, &g);
      const double fd[3] = {(rbf.value(x + Vector(e, 0, 0)) - rbf.value(x - Vector(e, 0, 0))) / (2 * e),
                            (rbf.value(x + Vector(0, e, 0)) - rbf.value(x - Vector(0, e, 0))) / (2 * e),
                            (rbf.value(x + Vector(0, 0, e)) - rbf.value(x - Vector(0, 0, e))) / (2 * e)};
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(g[k], fd[k], 1e-5 * (1 + std::abs(fd[k]))) << Rbf_options::kernel_name(kernel);
    }
  }
}

TEST(Rbf, GreedyFitReachesItsAccuracyWithFewerCentresThanConstraints) {
  const auto sphere = make_sphere();
  const Constraint_set set = constraints_of(*sphere, 2000, 0.02);
  Rbf_options o;
  o.accuracy = {Relative_length::Unit::absolute, 0.004};
  const Rbf_interpolant rbf(set.positions, set.values, o, 1, 1);
  EXPECT_GT(rbf.rounds(), 1);
  EXPECT_LT(rbf.centre_count(), set.size() / 2);
  EXPECT_LE(rbf.max_residual(), 0.004);
  EXPECT_LE(largest_residual(rbf, set), 0.004);  // over every constraint, centres or not
}

TEST(Rbf, MeshesLieOnTheSphereAndTorus) {
  for (const char* name : {"sphere", "torus"}) {
    const auto shape = make_shape(name);
    const Reconstruction r = reconstruct_rbf(sample_shape(*shape, {3000, 73}));
    EXPECT_TRUE(r.report.topology.watertight()) << name << ": " << r.report.topology.summary();
    EXPECT_EQ(r.report.topology.genus(), std::string(name) == "torus" ? 1 : 0) << name;
    EXPECT_EQ(r.report.topology.components, 1u) << name;
    EXPECT_LT(test::mean_error(r.mesh, *shape), 0.05 * r.report.mean_spacing) << name;
    EXPECT_GT(r.report.rbf_centres, 0u);
    EXPECT_LE(r.report.rbf_residual, r.report.rbf_accuracy) << name;
  }
}

TEST(Rbf, RejectsUnusableInput) {
  // All on a plane: the degree-1 polynomial is not determined.
  std::vector<Point> flat;
  std::vector<double> values;
  for (int i = 0; i < 20; ++i) flat.emplace_back(i % 5, i / 5, 0), values.push_back(0);
  EXPECT_THROW(Rbf_interpolant(flat, values, {}, 1, 1), Error);
  EXPECT_THROW(Rbf_interpolant(flat, std::vector<double>(3), {}, 1, 1), Error);
  EXPECT_THROW(Rbf_interpolant(std::vector<Point>(flat.begin(), flat.begin() + 4), std::vector<double>(4), {}, 1, 1), Error);
  Rbf_options bad;
  bad.accuracy.value = -1;
  EXPECT_THROW(bad.validate(), Error);
  EXPECT_THROW(Rbf_options::parse_kernel("gaussian"), Error);
}

TEST(Rbf, AssignmentFilesClosedAndManifold) {
  for (const char* name : {"sphere.off", "cat.off", "luigi.off", "bunny-1000.off", "hound.off"}) {
    MLSURF_REQUIRE_DATA(path, std::string("assignment/") + name);
    const Reconstruction r = reconstruct_rbf(read_points(path));
    EXPECT_TRUE(r.report.topology.watertight()) << name << ": " << r.report.topology.summary();
  }
}

// The compactly supported RBF interpolates every point: f(pⱼ) = 0 to the
// solve's precision without regularisation, with plain and with adaptive
// radii, and within a hundredth of a spacing with the default μ.
TEST(Csrbf, InterpolatesEveryPoint) {
  const auto torus = make_torus();
  const Point_cloud cloud = sample_shape(*torus, {3000, 74});
  for (double mu : {0.0, Mls_options().csrbf_regularisation})
  for (bool adaptive : {false, true}) {
    Mls_options o;
    o.method = Mls_options::Method::csrbf;
    o.adaptive_radius = adaptive;
    o.csrbf_regularisation = mu;
    o.cap_holes = false;  // the fit itself: no cap, no far-field prior
    o.far_field_weight = 0;
    const Mls_implicit_function_3 f(cloud, o);
    EXPECT_GT(f.csrbf_iterations(), 0);
    double worst = 0;
    for (const Point& p : cloud.points) worst = std::max(worst, std::abs(f(p)));
    EXPECT_LT(worst, (mu == 0 ? 1e-4 : 1e-2) * f.mean_spacing()) << (adaptive ? "adaptive" : "plain") << " mu " << mu;
    // Off the surface it has the sign of the side.
    const Point outside(1.4 + 0.3 * f.mean_spacing(), 0, 0), inside(1.4 - 0.3 * f.mean_spacing(), 0, 0);
    EXPECT_GT(f(outside), 0);
    EXPECT_LT(f(inside), 0);
  }
}

TEST(Csrbf, GradientMatchesFiniteDifferences) {
  const auto sphere = make_sphere();
  Mls_options o;
  o.method = Mls_options::Method::csrbf;
  o.cap_holes = false;
  const Mls_implicit_function_3 f(sample_shape(*sphere, {2000, 75}), o);
  const double e = 1e-6;
  for (const Point& x : {Point(0, 0, 1.01), Point(0.6, 0.6, 0.53), Point(-0.7, 0.1, -0.7)}) {
    const Vector g = f.gradient(x);
    const double fd[3] = {(f(x + Vector(e, 0, 0)) - f(x - Vector(e, 0, 0))) / (2 * e),
                          (f(x + Vector(0, e, 0)) - f(x - Vector(0, e, 0))) / (2 * e),
                          (f(x + Vector(0, 0, e)) - f(x - Vector(0, 0, e))) / (2 * e)};
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(g[k], fd[k], 1e-5) << k;
  }
}

TEST(Csrbf, MeshesLieOnTheSphereAndTorusAndTheAssignmentFilesClose) {
  for (const char* name : {"sphere", "torus"}) {
    const auto shape = make_shape(name);
    Reconstruction_options o;
    o.mls.method = Mls_options::Method::csrbf;
    const Reconstruction r = reconstruct_surface(sample_shape(*shape, {5000, 76}), o);
    EXPECT_TRUE(r.report.topology.watertight()) << name;
    EXPECT_EQ(r.report.topology.genus(), std::string(name) == "torus" ? 1 : 0) << name;
    EXPECT_EQ(r.report.topology.components, 1u) << name;
    EXPECT_LT(test::mean_error(r.mesh, *shape), 0.05 * r.report.mean_spacing) << name;
  }
  for (const char* name : {"sphere.off", "cat.off", "luigi.off", "bunny-1000.off", "hound.off"}) {
    MLSURF_REQUIRE_DATA(path, std::string("assignment/") + name);
    Reconstruction_options o;
    o.mls.method = Mls_options::Method::csrbf;
    const Reconstruction r = reconstruct_surface(read_points(path), o);
    EXPECT_TRUE(r.report.topology.watertight()) << name << ": " << r.report.topology.summary();
  }
}
