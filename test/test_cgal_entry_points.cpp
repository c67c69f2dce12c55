// The CGAL-style entry points against the plain ones: the same mesh through
// property maps, a Point_set_3 and another kernel; the point cloud's rules
// applied to what a caller gives.
#include <mlsurf/error.h>
#include <mlsurf/mls_implicit_function.h>
#include <mlsurf/point_cloud.h>
#include <mlsurf/shapes.h>
#include <mlsurf/surface_reconstruction.h>

#include <CGAL/Point_set_3.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/property_map.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <utility>
#include <vector>

using namespace mlsurf;

namespace {

const Point_cloud& torus() {
  static const Point_cloud cloud = sample_shape(*make_torus(), {3000, 5});
  return cloud;
}

template <class Mesh>
void expect_same_mesh(const Mesh& mesh, const Triangle_mesh& reference) {
  ASSERT_EQ(std::size_t(mesh.number_of_vertices()), reference.vertices.size());
  ASSERT_EQ(std::size_t(mesh.number_of_faces()), reference.triangles.size());
  std::size_t i = 0;
  for (auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    ASSERT_EQ(p.x(), reference.vertices[i].x());
    ASSERT_EQ(p.z(), reference.vertices[i].z());
    ++i;
  }
  EXPECT_TRUE(CGAL::is_closed(mesh));
}

}  // namespace

TEST(CgalEntryPoints, PairsWithPropertyMapsGiveTheSameMeshAndItsNormals) {
  const Reconstruction reference = reconstruct_surface(make_point_cloud(torus().points, torus().normals));
  using Pair = std::pair<Point, Vector>;
  std::vector<Pair> points;
  for (std::size_t i = 0; i < torus().size(); ++i) points.emplace_back(torus().points[i], 3.0 * torus().normals[i]);
  CGAL::Surface_mesh<Point> mesh;
  auto normals = mesh.add_property_map<CGAL::Surface_mesh<Point>::Vertex_index, Vector>("v:normal").first;
  EXPECT_TRUE(mls_surface_reconstruction(points, mesh,
                                         CGAL::parameters::point_map(CGAL::First_of_pair_property_map<Pair>())
                                             .normal_map(CGAL::Second_of_pair_property_map<Pair>())
                                             .vertex_normal_map(normals)));
  expect_same_mesh(mesh, reference.mesh);  // normals of length 3 are scaled to unit length first
  std::size_t i = 0;
  for (auto v : mesh.vertices()) ASSERT_EQ(normals[v], reference.mesh.normals[i++]);
}

TEST(CgalEntryPoints, PointSetWithAndWithoutNormals) {
  const Reconstruction reference = reconstruct_surface(make_point_cloud(torus().points, torus().normals));
  CGAL::Point_set_3<Point, Vector> with_normals(true), without_normals;
  for (std::size_t i = 0; i < torus().size(); ++i) {
    with_normals.insert(torus().points[i], torus().normals[i]);
    without_normals.insert(torus().points[i]);
  }
  CGAL::Surface_mesh<Point> mesh, estimated;
  EXPECT_TRUE(mls_surface_reconstruction(with_normals, mesh));
  expect_same_mesh(mesh, reference.mesh);
  EXPECT_TRUE(mls_surface_reconstruction(without_normals, estimated));  // normals estimated and oriented
  EXPECT_TRUE(CGAL::is_closed(estimated));
  const long euler = long(estimated.number_of_vertices()) - long(estimated.number_of_edges()) +
                     long(estimated.number_of_faces());
  EXPECT_EQ(euler, 0);  // a torus
}

TEST(CgalEntryPoints, SimpleCartesianPointsWithoutAWrapper) {
  using K = CGAL::Simple_cartesian<double>;
  using Pair = std::pair<K::Point_3, K::Vector_3>;
  std::vector<Pair> points;
  for (std::size_t i = 0; i < torus().size(); ++i) {
    const Point& p = torus().points[i];
    const Vector& n = torus().normals[i];
    points.emplace_back(K::Point_3(p.x(), p.y(), p.z()), K::Vector_3(n.x(), n.y(), n.z()));
  }
  const CGAL::First_of_pair_property_map<Pair> point_map;
  const CGAL::Second_of_pair_property_map<Pair> normal_map;
  const Mls_implicit_function_3 f(points.begin(), points.end(), point_map, normal_map);
  // Normals are scaled to unit length once more on the way in, which can move
  // their last bits: compare with the cloud the maps give.
  const Point_cloud given = make_point_cloud(torus().points, torus().normals);
  const Mls_implicit_function_3 reference(given);
  for (const Pair& p : points) {
    const Point q(p.first.x() + 0.01, p.first.y(), p.first.z());
    ASSERT_EQ(f(K::Point_3(q.x(), q.y(), q.z())), reference(q));  // the same function, any kernel's points
  }
  EXPECT_LT(f(f.get_inner_point()), 0);
  CGAL::Surface_mesh<K::Point_3> mesh;
  EXPECT_TRUE(mls_surface_reconstruction(points, mesh,
                                         CGAL::parameters::point_map(point_map).normal_map(normal_map)));
  expect_same_mesh(mesh, reconstruct_surface(given).mesh);
}

TEST(CgalEntryPoints, APointCloudKeepsItsRules) {
  const Point_cloud c = make_point_cloud({Point(0, 0, 0), Point(1, 0, 0), Point(0, 1, 0)},
                                         {Vector(0, 0, 10), Vector(0, 0, 0), Vector(NAN, 0, 1)});
  EXPECT_EQ(c.normals[0], Vector(0, 0, 1));
  EXPECT_EQ(c.normals[1], CGAL::NULL_VECTOR);
  EXPECT_EQ(c.normals[2], CGAL::NULL_VECTOR);
  EXPECT_EQ(c.invalid_normals, 2u);
  EXPECT_THROW(make_point_cloud({Point(0, 0, 0), Point(1, 0, 0)}, {Vector(0, 0, 1)}), Error);
  // Duplicates merge into the first, with the mean normal; where the
  // normals cancel, the first one's.
  Point_cloud d = make_point_cloud({Point(1, 0, 0), Point(0, 0, 0), Point(1, 0, 0), Point(0, 0, 0)},
                                   {Vector(1, 0, 0), Vector(0, 0, 1), Vector(0, 1, 0), Vector(0, 0, -1)});
  EXPECT_EQ(merge_duplicate_points(d), 2u);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d.points[0], Point(1, 0, 0));
  EXPECT_NEAR(d.normals[0].x(), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(d.normals[0].y(), std::sqrt(0.5), 1e-15);
  EXPECT_EQ(d.normals[1], Vector(0, 0, 1));
  EXPECT_EQ(merge_duplicate_points(d), 0u);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(make_point_cloud({Point(0, 0, 0), Point(inf, 0, 0)}), Error);
  // The entry points refuse what reconstruct_surface() refuses.
  std::vector<std::pair<Point, Vector>> two = {{Point(0, 0, 0), Vector(0, 0, 1)},
                                                   {Point(1, 0, 0), Vector(0, 0, 1)}};
  CGAL::Surface_mesh<Point> mesh;
  using Pair = std::pair<Point, Vector>;
  EXPECT_THROW(mls_surface_reconstruction(two, mesh,
                                          CGAL::parameters::point_map(CGAL::First_of_pair_property_map<Pair>())
                                              .normal_map(CGAL::Second_of_pair_property_map<Pair>())),
               Error);
  EXPECT_TRUE(mesh.is_empty());
}
