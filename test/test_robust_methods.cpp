// IMLS, RIMLS and APSS: exactness, robustness to noise, outliers and sharp edges.
#include <mlsurf/io.h>
#include <mlsurf/mls_implicit_function.h>
#include <mlsurf/reconstruct.h>
#include <mlsurf/shapes.h>

#include "test_support.h"

#include <cmath>
#include <random>

using namespace mlsurf;

namespace {

using Method = Mls_options::Method;

Reconstruction reconstruct(const Point_cloud& cloud, Method method) {
  Reconstruction_options o;
  o.mls.method = method;
  return reconstruct_surface(cloud, o);
}

}  // namespace

TEST(RobustMethods, ApssReproducesASphere) {
  const auto sphere = make_sphere(1.0);
  const Point_cloud cloud = sample_shape(*sphere, {5000, 51});
  for (double far_field_weight : {0.0, 0.1}) {
    Mls_options o;
    o.method = Method::apss;
    o.far_field_weight = far_field_weight;
    const Mls_implicit_function_3 f(cloud, o);
    std::mt19937 rng(52);
    std::normal_distribution<double> g(0, 1);
    std::uniform_real_distribution<double> offset(-0.1, 0.1);
    for (int i = 0; i < 200; ++i) {
      Vector d(g(rng), g(rng), g(rng));
      d = d / std::sqrt(d.squared_length());
      // Inside the support, within a tenth of h of the surface.
      const Point x = CGAL::ORIGIN + (1 + offset(rng) * f.radius()) * d;
      // Exact for the fit itself; with the far-field prior on (the default),
      // a point in a sparse spot of the random sample may see a trace of it
      // (up to 1.3e-3 h on this sample at the default radius).
      const double tolerance = far_field_weight == 0 ? 1e-9 : 2e-3;
      EXPECT_NEAR(f(x), sphere->signed_distance(x), tolerance * f.radius());
    }
  }
}

TEST(RobustMethods, RimlsKeepsSharpEdgesBetter) {
  const auto box = make_box();
  const Point_cloud cloud = sample_shape(*box, {20000, 53});
  const Reconstruction plain = reconstruct(cloud, Method::constraint), robust = reconstruct(cloud, Method::rimls);
  EXPECT_LT(test::mean_error(robust.mesh, *box), test::mean_error(plain.mesh, *box));
  // Near the edges and corners: vertices within 0.1 of two faces' planes.
  auto edge_error = [&](const Triangle_mesh& mesh) {
    double sum = 0;
    std::size_t n = 0;
    const double h[3] = {1.0, 0.7, 0.5};
    for (const Point& p : mesh.vertices) {
      int near = 0;
      for (int a = 0; a < 3; ++a) near += std::abs(std::abs(p[a]) - h[a]) < 0.1;
      if (near >= 2) sum += std::abs(box->signed_distance(p)), ++n;
    }
    return sum / double(n);
  };
  EXPECT_LT(edge_error(robust.mesh), edge_error(plain.mesh));
}

TEST(RobustMethods, RimlsResistsNoiseAndOutliers) {
  const auto sphere = make_sphere();
  const Point_cloud cloud = test::noisy_sphere_with_outliers();
  // The surface itself (the largest component; the isolated outliers make
  // small blobs of their own): RIMLS refits IMLS with weights that discount
  // the outliers and the noise, so its surface lies nearer the sphere.
  auto surface = [&](Method method) {
    Reconstruction_options o;
    o.mls.method = method;
    o.min_component = 0.99;
    o.remove_outliers = false;  // the fit alone must resist them
    return reconstruct_surface(cloud, o);
  };
  const Reconstruction plain = surface(Method::imls), robust = surface(Method::rimls);
  EXPECT_TRUE(robust.report.topology.watertight()) << robust.report.topology.summary();
  EXPECT_EQ(robust.report.topology.genus(), 0) << robust.report.topology.summary();
  EXPECT_LT(test::mean_error(robust.mesh, *sphere), test::mean_error(plain.mesh, *sphere));
  EXPECT_LT(test::mean_error(robust.mesh, *sphere), 0.005);
}

TEST(RobustMethods, GradientsPointAlongTheFiniteDifferences) {
  // RIMLS holds its robust weights constant (as the paper does); APSS uses
  // central differences: both must agree with the numerical gradient in direction.
  const auto torus = make_torus();
  const Point_cloud cloud = sample_shape(*torus, {10000, 55});
  for (Method method : {Method::imls, Method::rimls, Method::apss}) {
    Mls_options o;
    o.method = method;
    const Mls_implicit_function_3 f(cloud, o);
    for (std::size_t i = 0; i < cloud.size(); i += 500) {
      const Point x = cloud.points[i] + 0.05 * f.radius() * cloud.normals[i];
      Vector g;
      f.value_and_gradient(x, &g);
      const double e = 1e-5 * f.radius();
      Vector numeric(0, 0, 0);
      for (int a = 0; a < 3; ++a) {
        const Vector step(a == 0 ? e : 0, a == 1 ? e : 0, a == 2 ? e : 0);
        numeric = numeric + ((f(x + step) - f(x - step)) / (2 * e)) * Vector(a == 0, a == 1, a == 2);
      }
      const double cosine = g * numeric / std::sqrt(g.squared_length() * numeric.squared_length());
      EXPECT_GT(cosine, std::cos(5 * 3.14159265358979 / 180)) << Mls_options::method_name(method);
    }
  }
}

TEST(RobustMethods, AssignmentFilesClosedAndManifold) {
  for (Method method : {Method::imls, Method::rimls, Method::apss})
    for (const char* name : {"sphere.off", "cat.off", "luigi.off", "bunny-1000.off", "hound.off"}) {
      MLSURF_REQUIRE_DATA(path, std::string("assignment/") + name);
      const Reconstruction r = reconstruct(read_points(path), method);
      EXPECT_TRUE(r.report.topology.watertight()) << name << " " << Mls_options::method_name(method) << ": "
                                                  << r.report.topology.summary();
    }
}
