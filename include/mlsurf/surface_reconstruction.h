// mlsurf: reconstruction in CGAL's style: any point range and property maps
// in, any CGAL mesh out (a Surface_mesh, a Polyhedron_3).
#pragma once
#include <mlsurf/error.h>
#include <mlsurf/normals.h>
#include <mlsurf/point_cloud.h>
#include <mlsurf/reconstruct.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/Point_set_3.h>
#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <array>
#include <type_traits>
#include <utility>
#include <vector>

namespace mlsurf {

namespace internal {

// reconstruct_surface() on `cloud` (normals estimated where it has none),
// its mesh added to `output_mesh` through the maps of `np`.
template <class PolygonMesh, class NamedParameters>
bool reconstruct_into(Point_cloud cloud, PolygonMesh& output_mesh, const NamedParameters& np,
                      const Reconstruction_options& options) {
  if (!cloud.has_normals()) estimate_normals(cloud);
  const Reconstruction reconstruction = reconstruct_surface(cloud, options);
  const Triangle_mesh& mesh = reconstruction.mesh;

  using Vertex = typename boost::graph_traits<PolygonMesh>::vertex_descriptor;
  auto vertex_points = CGAL::parameters::choose_parameter(
      CGAL::parameters::get_parameter(np, CGAL::internal_np::vertex_point), get(CGAL::vertex_point, output_mesh));
  using Mesh_point = typename boost::property_traits<decltype(vertex_points)>::value_type;
  std::vector<Vertex> vertices;
  vertices.reserve(mesh.vertices.size());
  for (const Point& p : mesh.vertices) {
    vertices.push_back(add_vertex(output_mesh));
    put(vertex_points, vertices.back(), Mesh_point(p.x(), p.y(), p.z()));
  }
  using Vertex_normal_parameter =
      typename CGAL::internal_np::Get_param<typename NamedParameters::base, CGAL::internal_np::vertex_normal_map_t>::type;
  if constexpr (!std::is_same_v<Vertex_normal_parameter, CGAL::internal_np::Param_not_found>) {
    const auto normal_map = CGAL::parameters::get_parameter(np, CGAL::internal_np::vertex_normal_map);
    using Mesh_vector = typename boost::property_traits<Vertex_normal_parameter>::value_type;
    for (std::size_t i = 0; i < mesh.normals.size(); ++i) {
      const Vector& n = mesh.normals[i];
      put(normal_map, vertices[i], Mesh_vector(n.x(), n.y(), n.z()));
    }
  }
  bool manifold = reconstruction.report.topology.watertight();
  for (const auto& t : mesh.triangles) {
    const std::array<Vertex, 3> face = {vertices[t[0]], vertices[t[1]], vertices[t[2]]};
    if (CGAL::Euler::add_face(face, output_mesh) == boost::graph_traits<PolygonMesh>::null_face()) manifold = false;
  }
  return manifold;
}

}  // namespace internal

/// \brief Reconstructs the surface of `points` and adds it to `output_mesh`, as
/// CGAL's `poisson_surface_reconstruction_delaunay()` does.
///
/// `points` is any range; `np` may name a `point_map` (default: the
/// identity) and a `normal_map` (without one, mlsurf estimates and orients
/// the normals, as estimate_normals() does with its defaults), of any CGAL
/// kernel, and a `vertex_normal_map` of `output_mesh` that receives the
/// mesh's unit vertex normals. `options` are those of reconstruct_surface()
/// (method, radius, resolution, threads, ...). The mesh's points are of the
/// kernel of `output_mesh`'s vertex point map (or of `np`'s `vertex_point_map`).
///
/// \returns true when the mesh is a closed, oriented 2-manifold (it is on
///   every input mlsurf accepts; doc/how-it-works.md), false otherwise; the mesh
///   is added either way.
/// \throws Error for unusable input (NaN coordinates, too few points, a
///   normal count that does not match) or invalid options; `output_mesh` is
///   then unchanged.
template <class PointRange, class PolygonMesh, class NamedParameters = CGAL::parameters::Default_named_parameters>
bool mls_surface_reconstruction(const PointRange& points, PolygonMesh& output_mesh,
                                const NamedParameters& np = CGAL::parameters::default_values(),
                                const Reconstruction_options& options = {}) {
  using Helper = CGAL::Point_set_processing_3_np_helper<PointRange, NamedParameters>;
  const auto point_map = Helper::get_const_point_map(points, np);
  if constexpr (Helper::has_normal_map())
    return internal::reconstruct_into(
        make_point_cloud(points.begin(), points.end(), point_map, Helper::get_normal_map(points, np)), output_mesh,
        np, options);
  else
    return internal::reconstruct_into(make_point_cloud(points.begin(), points.end(), point_map), output_mesh, np,
                                      options);
}

/// \brief The same for a `CGAL::Point_set_3`, through its point and normal
/// maps (without a normal map, mlsurf estimates the normals).
template <class Point, class Vector, class PolygonMesh>
bool mls_surface_reconstruction(const CGAL::Point_set_3<Point, Vector>& points, PolygonMesh& output_mesh,
                                const Reconstruction_options& options = {}) {
  Point_cloud cloud = points.has_normal_map()
                          ? make_point_cloud(points.begin(), points.end(), points.point_map(), points.normal_map())
                          : make_point_cloud(points.begin(), points.end(), points.point_map());
  return internal::reconstruct_into(std::move(cloud), output_mesh, CGAL::parameters::default_values(), options);
}

}  // namespace mlsurf
