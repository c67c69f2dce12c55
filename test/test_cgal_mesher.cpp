// Mls_implicit_function_3 models CGAL's ImplicitFunction: CGAL's own surface
// mesher (Implicit_surface_3 + make_surface_mesh) meshes it.
#include <mlsurf/mesh_topology.h>
#include <mlsurf/mls_implicit_function.h>
#include <mlsurf/shapes.h>

#include <CGAL/Complex_2_in_triangulation_3.h>
#include <CGAL/IO/facets_in_complex_2_to_triangle_mesh.h>
#include <CGAL/Implicit_surface_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_default_triangulation_3.h>
#include <CGAL/make_surface_mesh.h>
#include <gtest/gtest.h>

#include <cmath>

using namespace mlsurf;

TEST(CgalMesher, MeshesTheMlsSphereClosedAndClose) {
  using Tr = CGAL::Surface_mesh_default_triangulation_3;
  using C2t3 = CGAL::Complex_2_in_triangulation_3<Tr>;
  using GT = Tr::Geom_traits;
  using Surface = CGAL::Implicit_surface_3<GT, Mls_implicit_function_3>;

  const Point_cloud cloud = sample_shape(*make_sphere(), {5000, 21});
  const Mls_implicit_function_3 f(cloud);
  ASSERT_LT(f(CGAL::ORIGIN), 0);  // the mesher needs the sphere's centre inside
  Tr triangulation;
  C2t3 complex(triangulation);
  const Surface surface(f, GT::Sphere_3(CGAL::ORIGIN, 4.0), 1e-6);
  const CGAL::Surface_mesh_default_criteria_3<Tr> criteria(30.0, 0.1, 0.01);
  CGAL::make_surface_mesh(complex, surface, criteria, CGAL::Manifold_tag());

  CGAL::Surface_mesh<Point> sm;
  CGAL::facets_in_complex_2_to_triangle_mesh(complex, sm);
  Triangle_mesh mesh;
  for (auto v : sm.vertices()) mesh.vertices.push_back(sm.point(v));
  for (auto face : sm.faces()) {
    std::array<std::uint32_t, 3> t;
    int k = 0;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(face), sm)) t[std::size_t(k++)] = std::uint32_t(v.idx());
    mesh.triangles.push_back(t);
  }
  const Mesh_topology topology = analyze_topology(mesh);
  EXPECT_GT(mesh.triangles.size(), 200u);
  EXPECT_TRUE(topology.closed()) << topology.summary();
  EXPECT_TRUE(topology.manifold()) << topology.summary();
  EXPECT_EQ(topology.genus(), 0);
  for (const Point& p : mesh.vertices) EXPECT_NEAR(std::sqrt((p - CGAL::ORIGIN).squared_length()), 1.0, 0.01);
}
