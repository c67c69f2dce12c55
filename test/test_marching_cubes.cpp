// Marching cubes: closed, manifold, oriented output on random fields and SDFs.
#include <mlsurf/marching_cubes.h>
#include <mlsurf/mesh_topology.h>
#include <mlsurf/internal/post_process.h>
#include <mlsurf/shapes.h>

#include "test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

using namespace mlsurf;
using mlsurf::test::signed_volume;

namespace {

Grid_values dense_values(int n, double size, const std::function<double(int, int, int)>& value) {
  Grid_3 grid;
  grid.origin = Point(-size / 2, -size / 2, -size / 2);
  grid.cell_size = {size / n, size / n, size / n};
  grid.cells = {n, n, n};
  Grid_values values(grid);
  values.allocate_all();
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) values.set(i, j, k, float(value(i, j, k)));
  return values;
}

std::size_t crossing_edges(const Grid_values& values) {
  const auto& cells = values.grid().cells;
  std::size_t count = 0;
  for (int k = 0; k <= cells[2]; ++k)
    for (int j = 0; j <= cells[1]; ++j)
      for (int i = 0; i <= cells[0]; ++i) {
        float a, b;
        values.value(i, j, k, a);
        for (int axis = 0; axis < 3; ++axis) {
          if (!values.value(i + (axis == 0), j + (axis == 1), k + (axis == 2), b)) continue;
          count += (a < 0) != (b < 0);
        }
      }
  return count;
}

void expect_watertight(const Triangle_mesh& mesh, const std::string& what) {
  const Mesh_topology t = analyze_topology(mesh);
  EXPECT_TRUE(t.closed()) << what << ": " << t.summary();
  EXPECT_TRUE(t.manifold()) << what << ": " << t.summary();
  EXPECT_TRUE(t.oriented()) << what << ": " << t.summary();
  EXPECT_EQ(t.degenerate_triangles, 0u) << what;
}

}  // namespace

TEST(MarchingCubes, RandomFieldsGiveWatertightOutwardMeshes) {
  std::mt19937 rng(1);
  int meshed = 0;
  for (int trial = 0; trial < 1200; ++trial) {
    const int n = 3 + trial % 6;
    // A third of the fields take values in {−1, 0, 1}: many nodes exactly at the iso-value.
    const bool integer = trial % 3 == 0;
    std::uniform_real_distribution<double> u(-1, 1);
    std::uniform_int_distribution<int> z(-1, 1);
    const Grid_values values = dense_values(n, 1.0, [&](int i, int j, int k) {
      if (i == 0 || j == 0 || k == 0 || i == n || j == n || k == n) return 1.0;  // keep the zero set inside
      return integer ? double(z(rng)) : u(rng);
    });
    const Triangle_mesh mesh = marching_cubes(values);
    EXPECT_GE(mesh.vertices.size(), crossing_edges(values));
    if (mesh.triangles.empty()) continue;  // no inside node drawn
    ++meshed;
    const std::string what = "trial " + std::to_string(trial);
    expect_watertight(mesh, what);
    EXPECT_GT(signed_volume(mesh), 0) << what << ": normals must point outward";
  }
  EXPECT_GE(meshed, 1000);
}

TEST(MarchingCubes, SphereAndTorusSdf) {
  for (const auto& shape : {make_sphere(0.7), make_torus(0.6, 0.25)}) {
    const int n = 48;
    const double size = 2.0, h = size / n;
    const Grid_values values = dense_values(n, size, [&](int i, int j, int k) {
      return shape->signed_distance(Point(-1 + i * h, -1 + j * h, -1 + k * h));
    });
    const Triangle_mesh mesh = marching_cubes(values);
    expect_watertight(mesh, shape->name());
    const Mesh_topology t = analyze_topology(mesh);
    EXPECT_EQ(t.components, 1u);
    EXPECT_EQ(t.genus(), shape->genus()) << shape->name();
    EXPECT_GT(signed_volume(mesh), 0);
    // One vertex per crossing edge, welded across cells.
    EXPECT_EQ(mesh.vertices.size(), crossing_edges(values)) << shape->name();
    for (const Point& p : mesh.vertices) EXPECT_LT(std::abs(shape->signed_distance(p)), 0.05 * h);
  }
}

TEST(MarchingCubes, CellsWithMissingCornersAreSkipped) {
  Grid_3 grid;
  grid.cells = {16, 8, 8};
  Grid_values values(grid);
  values.allocate({Grid_values::brick_key(0, 0, 0)});  // only one brick of two along x
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 8; ++i) values.set(i, j, k, float(i) - 3.5f);
  const Triangle_mesh mesh = marching_cubes(values);
  EXPECT_FALSE(mesh.triangles.empty());
  for (const Point& p : mesh.vertices) EXPECT_NEAR(p.x(), 3.5, 1e-6);
}

TEST(MarchingCubes, SameMeshOnOneAndTwoThreads) {
  // A random field over many bricks: pieces meshed in parallel and joined in
  // order must give the serial mesh exactly, and weld the vertices of the
  // edges that pieces share (a vertex left twice would open the mesh).
  std::mt19937 random(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const int n = 70;
  const Grid_values values = dense_values(n, 1.0, [&](int i, int j, int k) {
    if (i == 0 || j == 0 || k == 0 || i == n || j == n || k == n) return 1.0;  // keep the zero set inside
    return u(random);
  });
  ASSERT_GT(values.brick_count(), 64u);  // more than one piece of 32 bricks
  const Triangle_mesh one = marching_cubes(values, 0.0, 1), two = marching_cubes(values, 0.0, 2);
  EXPECT_EQ(one.triangles, two.triangles);
  ASSERT_EQ(one.vertices.size(), two.vertices.size());
  for (std::size_t q = 0; q < one.vertices.size(); ++q) EXPECT_EQ(one.vertices[q], two.vertices[q]) << q;
  EXPECT_GE(two.vertices.size(), crossing_edges(values));
  expect_watertight(two, "random field");
}

// Grid normals: the interpolated central differences of the values, and the
// triangles' own normal only where those vanish.
TEST(GridNormals, FollowTheFieldsGradientOnASphere) {
  const int n = 32;
  const double size = 2.0, r = 0.6;
  const Grid_values values = dense_values(n, size, [&](int i, int j, int k) {
    const double x = -size / 2 + i * size / n, y = -size / 2 + j * size / n, z = -size / 2 + k * size / n;
    return std::sqrt(x * x + y * y + z * z) - r;
  });
  Triangle_mesh mesh = marching_cubes(values, 0.0, 1);
  ASSERT_GT(mesh.vertices.size(), 100u);
  compute_grid_normals(mesh, values, 2);
  ASSERT_EQ(mesh.normals.size(), mesh.vertices.size());
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Vector out = mesh.vertices[v] - CGAL::ORIGIN, radial = out / std::sqrt(out.squared_length());
    EXPECT_NEAR(std::sqrt(mesh.normals[v].squared_length()), 1.0, 1e-12);
    EXPECT_GT(mesh.normals[v] * radial, std::cos(0.05)) << "vertex " << v;
  }
}

TEST(GridNormals, WhereTheBoxCutsTheSolidTheyAreTheTrianglesNormals) {
  // A solid ball of radius 1.3 in a box of half-width 1: the box cuts it on
  // all six faces (raise_boundary), nearly flat, and there the field's
  // differences read the inside's values, not the cut's. Vertices in the
  // outermost cells take their triangles' normals, within 2° of the face's.
  const int n = 24;
  Grid_values values = dense_values(n, 2.0, [&](int i, int j, int k) {
    const double x = -1 + i * 2.0 / n, y = -1 + j * 2.0 / n, z = -1 + k * 2.0 / n;
    return std::sqrt(x * x + y * y + z * z) - 1.3;
  });
  values.raise_boundary(0.5f);
  Triangle_mesh mesh = marching_cubes(values, 0.0, 1);
  compute_grid_normals(mesh, values, 2);
  std::vector<Vector> area(mesh.vertices.size(), CGAL::NULL_VECTOR);
  for (const auto& t : mesh.triangles) {
    const Vector normal = CGAL::cross_product(mesh.vertices[t[1]] - mesh.vertices[t[0]],
                                                mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    for (std::uint32_t v : t) area[v] = area[v] + normal;
  }
  std::size_t checked = 0, outermost = 0;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    const std::array<double, 3> g = values.grid().to_grid(mesh.vertices[v]);
    int faces = 0, axis = 0;
    double side = 0;
    for (int a = 0; a < 3; ++a)
      if (g[a] < 1 || g[a] > n - 1) ++faces, axis = a, side = g[a] < 1 ? -1 : 1;
    if (faces == 0) continue;
    ++outermost;
    EXPECT_GT(mesh.normals[v] * area[v] / std::sqrt(area[v].squared_length()), 1 - 1e-12) << "vertex " << v;
    if (faces != 1) continue;
    // within the cut's disc (radius √(1.3² − 1) = 0.83 on the face), away
    // from its rim, where the sphere's own surface meets it
    double r2 = 0;
    for (int a = 0; a < 3; ++a)
      if (a != axis) r2 += CGAL::square(mesh.vertices[v][a]);
    if (r2 > 0.6 * 0.6) continue;
    ++checked;
    const Vector face(axis == 0 ? side : 0, axis == 1 ? side : 0, axis == 2 ? side : 0);
    EXPECT_GT(mesh.normals[v] * face, std::cos(0.035)) << "vertex " << v << " on the face along axis " << axis;
  }
  EXPECT_GT(checked, 100u);
  EXPECT_GT(outermost, checked);
}

TEST(GridNormals, FallBackToTheTrianglesWhereTheFieldIsFlat) {
  const Grid_values values = dense_values(4, 1.0, [](int, int, int) { return 0.25; });
  Triangle_mesh mesh;
  mesh.vertices = {Point(0, 0, 0), Point(0.2, 0, 0), Point(0, 0.2, 0)};
  mesh.triangles = {{0, 1, 2}};
  compute_grid_normals(mesh, values, 2);
  for (const Vector& normal : mesh.normals) EXPECT_EQ(normal, Vector(0, 0, 1));
}
