// Mesh sampling: on the surface, area-uniform, oriented, defects as asked.
#include <mlsurf/error.h>
#include <mlsurf/io.h>
#include <mlsurf/mesh_sampling.h>

#include "test_support.h"

#include <cmath>

using namespace mlsurf;

namespace {

// The unit cube [0,1]³ as 12 outward triangles.
Triangle_mesh cube() {
  Triangle_mesh m;
  for (int c = 0; c < 8; ++c) m.vertices.emplace_back(c & 1, c >> 1 & 1, c >> 2 & 1);
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

// Distance from p to the cube's surface (p inside or on it).
double to_surface(const Point& p) {
  double d = 1;
  for (int a = 0; a < 3; ++a) d = std::min({d, std::abs(p[a]), std::abs(1 - p[a])});
  return d;
}

}  // namespace

TEST(MeshSampling, OnTheSurfaceOutwardAndAreaUniform) {
  Mesh_sample_options o;
  o.count = 60000;
  const Point_cloud c = sample_mesh(cube(), o);
  ASSERT_EQ(c.size(), o.count);
  int per_face[6] = {};
  for (std::size_t i = 0; i < c.size(); ++i) {
    EXPECT_LT(to_surface(c.points[i]), 1e-12);
    EXPECT_GT((c.points[i] - Point(0.5, 0.5, 0.5)) * c.normals[i], 0) << "normals point outward";
    for (int a = 0; a < 3; ++a)
      if (std::abs(std::abs(c.normals[i][a]) - 1) < 1e-12) ++per_face[2 * a + (c.normals[i][a] > 0)];
  }
  for (int f : per_face) EXPECT_NEAR(f, 10000, 400);  // equal areas, ±4σ
}

TEST(MeshSampling, FixedSeedIsRepeatable) {
  Mesh_sample_options o;
  o.count = 1000;
  o.noise = 0.01;
  const Point_cloud a = sample_mesh(cube(), o), b = sample_mesh(cube(), o);
  EXPECT_EQ(a.points, b.points);
  o.seed = 2;
  EXPECT_NE(sample_mesh(cube(), o).points, a.points);
}

TEST(MeshSampling, Defects) {
  Mesh_sample_options o;
  o.count = 20000;
  o.noise = 0.01;
  Point_cloud c = sample_mesh(cube(), o);
  double sum2 = 0;
  for (const Point& p : c.points) sum2 += CGAL::square(to_surface(p));
  // Mostly the normal component of the noise; σ = 0.01 × √3.
  EXPECT_NEAR(std::sqrt(sum2 / double(c.size())), 0.01 * std::sqrt(3.0), 0.006);

  o = Mesh_sample_options();
  o.count = 20000;
  o.holes = 3;
  o.hole_radius = 0.1;
  c = sample_mesh(cube(), o);
  EXPECT_EQ(c.size(), 20000u);

  o = Mesh_sample_options();
  o.count = 20000;
  o.flipped_fraction = 0.25;
  c = sample_mesh(cube(), o);
  std::size_t inward = 0;
  for (std::size_t i = 0; i < c.size(); ++i) inward += (c.points[i] - Point(0.5, 0.5, 0.5)) * c.normals[i] < 0;
  EXPECT_NEAR(double(inward) / double(c.size()), 0.25, 0.02);

  o = Mesh_sample_options();
  o.count = 20000;
  o.outlier_fraction = 0.1;
  c = sample_mesh(cube(), o);
  std::size_t off = 0;
  for (const Point& p : c.points) off += to_surface(p) > 1e-9;
  EXPECT_NEAR(double(off) / double(c.size()), 0.1, 0.01);

  o = Mesh_sample_options();
  o.count = 20000;
  o.nonuniform = 0.9;
  c = sample_mesh(cube(), o);
  std::size_t low = 0;
  for (const Point& p : c.points) low += p.x() < 0.5;
  EXPECT_GT(double(low) / double(c.size()), 0.6);
}

TEST(MeshSampling, BadOptionsAndMeshes) {
  Mesh_sample_options o;
  o.nonuniform = 1;
  EXPECT_THROW(sample_mesh(cube(), o), Error);
  o = Mesh_sample_options();
  o.holes = 50;
  o.hole_radius = 0.9;
  EXPECT_THROW(sample_mesh(cube(), o), Error);
  Triangle_mesh flat;
  flat.vertices = {Point(0, 0, 0), Point(1, 0, 0), Point(2, 0, 0)};
  flat.triangles = {{0, 1, 2}};
  EXPECT_THROW(sample_mesh(flat, Mesh_sample_options()), Error);
}

TEST(MeshSampling, ReferenceMeshes) {
  MLSURF_REQUIRE_DATA(path, "meshes/bunny.off");
  Mesh_sample_options o;
  o.count = 5000;
  const Point_cloud c = sample_mesh(read_mesh(path), o);
  EXPECT_EQ(c.size(), 5000u);
  EXPECT_TRUE(c.has_valid_normals());
}
