// Multi-level partition of unity: it reproduces a sampled plane, a sampled
// sphere's quadric and a sampled box's edges and corners, splits to its tolerance, is the same at any
// thread count, and its meshes lie on the analytic surfaces and are closed.
#include <mlsurf/error.h>
#include <mlsurf/io.h>
#include <mlsurf/partition_of_unity.h>
#include <mlsurf/reconstruct.h>
#include <mlsurf/shapes.h>

#include "test_support.h"

#include <omp.h>

#include <cmath>
#include <random>

using namespace mlsurf;

namespace {

Reconstruction reconstruct_mpu(const Point_cloud& cloud) {
  Reconstruction_options o;
  o.mls.method = Mls_options::Method::mpu;
  return reconstruct_surface(cloud, o);
}

// Spacing 1 and a diagonal of 1 make the tolerance's units plain.
Mpu_function fit(const Point_cloud& cloud, double tolerance, double reach) {
  Mpu_options o;
  o.tolerance = {Relative_length::Unit::absolute, tolerance};
  return Mpu_function(cloud.points, cloud.normals, o, 1, 1, reach);
}

}  // namespace

TEST(PartitionOfUnity, ReproducesAPlane) {
  // A tilted plane through (0.1, 0.2, 0.3), sampled on a jittered grid.
  const Vector n = Vector(1, 2, 2) / 3;
  const Vector a = Vector(2, -1, 0) / std::sqrt(5.0), b = CGAL::cross_product(n, a);
  const Point o(0.1, 0.2, 0.3);
  std::mt19937 rng(81);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  Point_cloud cloud;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) {
      cloud.points.push_back(o + (i - 20 + jitter(rng)) * 0.05 * a + (j - 20 + jitter(rng)) * 0.05 * b);
      cloud.normals.push_back(n);
    }
  const Mpu_function f = fit(cloud, 1e-6, 0.2);
  for (const Point& x : {o, o + 0.1 * n + 0.3 * a, o - 0.05 * n - 0.4 * b + 0.2 * a}) {
    double value;
    Vector g;
    ASSERT_TRUE(f.evaluate(x, value, &g));
    EXPECT_NEAR(value, (x - o) * n, 1e-9);
    EXPECT_NEAR(g.x(), n.x(), 1e-8);
    EXPECT_NEAR(g.y(), n.y(), 1e-8);
    EXPECT_NEAR(g.z(), n.z(), 1e-8);
  }
  EXPECT_LT(f.max_error(), 1e-9);
}

TEST(PartitionOfUnity, ReproducesASphereQuadric) {
  // The general quadric through points and normals of a sphere is
  // (‖x − c‖² − r²)/(2r) in every cell, so the blend is that too.
  const auto sphere = make_sphere(1.0);
  const Point_cloud cloud = sample_shape(*sphere, {5000, 86});
  const Mpu_function f = fit(cloud, 1e-6, 0.1);
  EXPECT_LT(f.max_error(), 1e-9);
  std::mt19937 rng(87);
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> offset(-0.08, 0.08);
  for (int i = 0; i < 200; ++i) {
    Vector d(g(rng), g(rng), g(rng));
    d = d / std::sqrt(d.squared_length());
    const Point x = CGAL::ORIGIN + (1 + offset(rng)) * d;
    double value;
    ASSERT_TRUE(f.evaluate(x, value));
    EXPECT_NEAR(value, ((x - CGAL::ORIGIN).squared_length() - 1) / 2, 1e-9);
  }
}

// A box's faces are planes: where its creases and corners get a fit per
// face, joined by max, the function vanishes on every edge and corner to
// rounding, with a few hundred cells. Without those fits the quadrics round
// the edges off, and the cells split to the depth limit along them.
TEST(PartitionOfUnity, ReproducesABoxsEdgesAndCorners) {
  const auto box = make_box();  // half sides 1, 0.7, 0.5
  Sample_options so;
  so.count = 20000;
  so.seed = 3;
  const Point_cloud cloud = sample_shape(*box, so);
  const double spacing = 0.0125;
  double worst[2] = {0, 0};
  std::size_t cells[2] = {0, 0};
  for (int sharp = 0; sharp < 2; ++sharp) {
    Mpu_options o;
    o.sharp_angle = sharp ? 30 : 0;
    const Mpu_function f(cloud.points, cloud.normals, o, spacing, 2.5, 3 * spacing);
    cells[sharp] = f.cell_count();
    for (int i = 0; i <= 50; ++i) {
      const double t = -1 + 2.0 * i / 50;
      for (const Point& x : {Point(t, 0.7, 0.5), Point(t, -0.7, -0.5), Point(1, 0.7 * t, -0.5), Point(-1, -0.7, 0.5 * t),
                             Point(1, 0.7, 0.5), Point(-1, -0.7, -0.5)}) {
        double value;
        ASSERT_TRUE(f.evaluate(x, value));
        worst[sharp] = std::max(worst[sharp], std::abs(value));
      }
    }
    if (sharp) EXPECT_GT(f.sharp_cell_count(), 0u);
  }
  EXPECT_LT(worst[1], 1e-12);
  EXPECT_GT(worst[0], 0.1 * spacing);
  EXPECT_LT(cells[1], 500u);
  EXPECT_GT(cells[0], 20 * cells[1]);
}

TEST(PartitionOfUnity, SplitsUntilTheTorusIsFittedToItsTolerance) {
  const auto torus = make_torus();
  const Point_cloud cloud = sample_shape(*torus, {20000, 82});
  for (double tolerance : {1e-3, 1e-4}) {
    const Mpu_function f = fit(cloud, tolerance, 0.1);
    // A torus is no quadric, so the cells must shrink: deeper for the
    // finer tolerance.
    EXPECT_GT(f.depth(), 1);
    double worst = 0;
    for (const Point& p : cloud.points) {
      double value;
      ASSERT_TRUE(f.evaluate(p, value));
      worst = std::max(worst, std::abs(value));
    }
    EXPECT_LT(worst, 2 * tolerance) << tolerance;
  }
  EXPECT_GT(fit(cloud, 1e-4, 0.1).cell_count(), fit(cloud, 1e-3, 0.1).cell_count());
}

TEST(PartitionOfUnity, DefinedWithinItsReachOnly) {
  const auto sphere = make_sphere();
  const Point_cloud cloud = sample_shape(*sphere, {5000, 83});
  const Mpu_function f = fit(cloud, 1e-3, 0.1);
  double value;
  EXPECT_TRUE(f.evaluate(Point(0, 0, 1.09), value));
  EXPECT_GT(value, 0);
  EXPECT_TRUE(f.evaluate(Point(0, 0, 0.91), value));
  EXPECT_LT(value, 0);
  EXPECT_FALSE(f.evaluate(Point(0, 0, 5), value));
}

TEST(PartitionOfUnity, TheSameAtEveryThreadCount) {
  const auto torus = make_torus();
  const Point_cloud cloud = sample_shape(*torus, {8000, 84});
  omp_set_num_threads(1);
  const Mpu_function one = fit(cloud, 1e-3, 0.1);
  omp_set_num_threads(2);
  const Mpu_function two = fit(cloud, 1e-3, 0.1);
  ASSERT_EQ(one.cell_count(), two.cell_count());
  for (const Point& p : cloud.points) {
    double a, b;
    ASSERT_TRUE(one.evaluate(p + Vector(0.01, 0, 0), a));
    ASSERT_TRUE(two.evaluate(p + Vector(0.01, 0, 0), b));
    ASSERT_EQ(a, b);
  }
}

TEST(PartitionOfUnity, MeshesLieOnTheSphereAndTorus) {
  for (const char* name : {"sphere", "torus"}) {
    const auto shape = make_shape(name);
    const Reconstruction r = reconstruct_mpu(sample_shape(*shape, {5000, 85}));
    EXPECT_TRUE(r.report.topology.watertight()) << name << ": " << r.report.topology.summary();
    EXPECT_EQ(r.report.topology.genus(), std::string(name) == "torus" ? 1 : 0) << name;
    EXPECT_EQ(r.report.topology.components, 1u) << name;
    EXPECT_LT(test::mean_error(r.mesh, *shape), 0.02 * r.report.mean_spacing) << name;
    EXPECT_GT(r.report.mpu_cells, 0u);
  }
}

TEST(PartitionOfUnity, RejectsUnusableInput) {
  Point_cloud few;
  for (int i = 0; i < 10; ++i) few.points.emplace_back(i, i * i, 0), few.normals.emplace_back(0, 0, 1);
  EXPECT_THROW(fit(few, 1e-3, 1), Error);
  Point_cloud mismatched = few;
  mismatched.normals.pop_back();
  EXPECT_THROW(Mpu_function(mismatched.points, mismatched.normals, {}, 1, 1, 1), Error);
  Mpu_options bad;
  bad.min_points = 3;
  EXPECT_THROW(bad.validate(), Error);
  bad = {};
  bad.tolerance.value = 0;
  EXPECT_THROW(bad.validate(), Error);
}

TEST(PartitionOfUnity, AssignmentFilesClosedAndManifold) {
  for (const char* name : {"sphere.off", "cat.off", "luigi.off", "bunny-1000.off", "hound.off"}) {
    MLSURF_REQUIRE_DATA(path, std::string("assignment/") + name);
    const Reconstruction r = reconstruct_mpu(read_points(path));
    EXPECT_TRUE(r.report.topology.watertight()) << name << ": " << r.report.topology.summary();
  }
}
