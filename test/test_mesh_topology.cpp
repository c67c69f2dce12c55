// analyze_topology on meshes whose answer is known.
#include <mlsurf/mesh_topology.h>

#include <gtest/gtest.h>

#include "test_support.h"

using namespace mlsurf;
using mlsurf::test::torus_mesh;

namespace {

Triangle_mesh tetrahedron() {
  Triangle_mesh m;
  m.vertices = {Point(0, 0, 0), Point(1, 0, 0), Point(0, 1, 0), Point(0, 0, 1)};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}


}  // namespace

TEST(MeshTopology, TetrahedronIsAClosedSphere) {
  const Mesh_topology t = analyze_topology(tetrahedron());
  EXPECT_TRUE(t.watertight());
  EXPECT_EQ(t.euler_characteristic, 2);
  EXPECT_EQ(t.genus(), 0);
  EXPECT_EQ(t.components, 1u);
}

TEST(MeshTopology, TorusHasGenusOne) {
  const Mesh_topology t = analyze_topology(torus_mesh(12, 8));
  EXPECT_TRUE(t.watertight());
  EXPECT_EQ(t.genus(), 1);
}

TEST(MeshTopology, OpenMisorientedAndNonManifold) {
  Triangle_mesh open = tetrahedron();
  open.triangles.pop_back();
  Mesh_topology t = analyze_topology(open);
  EXPECT_FALSE(t.closed());
  EXPECT_EQ(t.boundary_edges, 3u);
  EXPECT_EQ(t.genus(), -1);

  Triangle_mesh flipped = tetrahedron();
  std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
  t = analyze_topology(flipped);
  EXPECT_TRUE(t.closed());
  EXPECT_FALSE(t.oriented());
  EXPECT_EQ(t.misoriented_edges, 3u);

  Triangle_mesh fin = tetrahedron();
  fin.vertices.emplace_back(1, 1, 1);
  fin.triangles.push_back({0, 1, 4});  // a third triangle on edge 0-1
  t = analyze_topology(fin);
  EXPECT_EQ(t.non_manifold_edges, 1u);
  EXPECT_FALSE(t.manifold());

  // Two tetrahedra sharing one vertex: closed, edge-manifold, but the vertex is not.
  Triangle_mesh bowtie = tetrahedron();
  for (const Point& p : tetrahedron().vertices) bowtie.vertices.push_back(Point(-p.x(), -p.y(), -p.z()));
  for (auto tri : tetrahedron().triangles) {
    for (auto& v : tri) v = v == 0 ? 0 : v + 4;
    std::swap(tri[1], tri[2]);
    bowtie.triangles.push_back(tri);
  }
  t = analyze_topology(bowtie);
  EXPECT_TRUE(t.closed());
  EXPECT_TRUE(t.edge_manifold());
  EXPECT_EQ(t.non_manifold_vertices, 1u);
}

TEST(MeshTopology, DegenerateTriangles) {
  Triangle_mesh m = tetrahedron();
  m.triangles.push_back({0, 0, 1});
  m.vertices.emplace_back(2, 0, 0);
  m.triangles.push_back({0, 1, 4});  // collinear: zero area
  EXPECT_EQ(analyze_topology(m).degenerate_triangles, 2u);
}

TEST(MeshTopology, ComponentsAndTheirGenus) {
  Triangle_mesh two = torus_mesh(10, 6);
  const Triangle_mesh tet = tetrahedron();
  const auto offset = std::uint32_t(two.vertices.size());
  for (const Point& p : tet.vertices) two.vertices.push_back(p + Vector(10, 0, 0));
  for (auto tri : tet.triangles) two.triangles.push_back({tri[0] + offset, tri[1] + offset, tri[2] + offset});
  const Mesh_topology t = analyze_topology(two);
  EXPECT_EQ(t.components, 2u);
  EXPECT_EQ(t.component_genus, (std::vector<int>{1, 0}));
  EXPECT_EQ(t.genus(), 1);
}

// Thousands of vertices, so the parallel runs over vertices each hold some,
// with defects in several of them: every count is the same at any thread
// count, and the known ones are right.
TEST(MeshTopology, ThreadCountDoesNotChangeTheAnswer) {
  Triangle_mesh mesh;
  for (int copy = 0; copy < 6; ++copy) {
    const Triangle_mesh t = torus_mesh(40, 20);
    const auto offset = std::uint32_t(mesh.vertices.size());
    for (const Point& p : t.vertices) mesh.vertices.push_back(p + Vector(10.0 * copy, 0, 0));
    for (auto tri : t.triangles) mesh.triangles.push_back({tri[0] + offset, tri[1] + offset, tri[2] + offset});
  }
  std::swap(mesh.triangles[5][1], mesh.triangles[5][2]);  // misoriented, in the first torus
  mesh.triangles.erase(mesh.triangles.begin() + 4000);     // a hole in the third
  const Mesh_topology one = analyze_topology(mesh, 1);
  EXPECT_EQ(one.components, 6u);
  EXPECT_EQ(one.misoriented_edges, 3u);
  EXPECT_EQ(one.boundary_edges, 3u);
  EXPECT_EQ(one.component_genus, (std::vector<int>{1, 1, -1, 1, 1, 1}));
  for (int threads : {2, 3, 7}) {
    const Mesh_topology many = analyze_topology(mesh, threads);
    EXPECT_EQ(many.to_json(), one.to_json()) << threads << " threads";
    EXPECT_EQ(many.boundary_edges, one.boundary_edges);
    EXPECT_EQ(many.misoriented_edges, one.misoriented_edges);
    EXPECT_EQ(many.non_manifold_vertices, one.non_manifold_vertices);
    EXPECT_EQ(many.component_genus, one.component_genus);
  }
}
