// The CGAL Poisson wrapper: a closed mesh where CGAL succeeds, an Error where it crashes.
#include <mlsurf/error.h>
#include <mlsurf/io.h>
#include <mlsurf/poisson.h>
#include <mlsurf/shapes.h>

#include "test_support.h"

#include <cmath>

using namespace mlsurf;

TEST(Poisson, SphereSampleGivesAClosedOutwardSphere) {
  const Point_cloud cloud = sample_shape(*make_sphere(), {5000, 71});
  const Reconstruction r = reconstruct_poisson(cloud);
  EXPECT_EQ(r.report.method, "poisson");
  EXPECT_TRUE(r.report.topology.watertight()) << r.report.topology.summary();
  EXPECT_EQ(r.report.topology.genus(), 0);
  double volume = 0;
  for (const auto& t : r.mesh.triangles)
    volume += CGAL::cross_product(r.mesh.vertices[t[1]] - CGAL::ORIGIN, r.mesh.vertices[t[2]] - CGAL::ORIGIN) *
              (r.mesh.vertices[t[0]] - CGAL::ORIGIN) / 6;
  EXPECT_NEAR(volume, 4.18879, 0.1) << "outward orientation encloses the sphere's volume";
  for (const Point& p : r.mesh.vertices) EXPECT_NEAR(std::sqrt((p - CGAL::ORIGIN).squared_length()), 1.0, 0.02);
}

TEST(Poisson, ACrashInCgalBecomesAnError) {
  // CGAL 5.5's Poisson fails on the 642-point sphere.off (a precondition in
  // Triangulation_utils_3.h): in a release build that is undefined behaviour,
  // mostly a segmentation fault, sometimes a torn mesh. Either way this process
  // must survive, with an Error or with a report that tells the truth.
  MLSURF_REQUIRE_DATA(path, "assignment/sphere.off");
  try {
    const Reconstruction r = reconstruct_poisson(read_points(path));
    EXPECT_EQ(r.report.topology.triangles, r.mesh.triangles.size());
    EXPECT_EQ(r.report.topology.closed(), analyze_topology(r.mesh).closed());
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("Poisson"), std::string::npos);
  }
}

TEST(Poisson, RefusesBadInput) {
  Point_cloud no_normals = sample_shape(*make_sphere(), {500, 72});
  no_normals.normals.clear();
  EXPECT_THROW(reconstruct_poisson(no_normals), Error);
  Poisson_options bad;
  bad.sm_angle = 90;
  EXPECT_THROW(reconstruct_poisson(sample_shape(*make_sphere(), {500, 72}), bad), Error);
}
