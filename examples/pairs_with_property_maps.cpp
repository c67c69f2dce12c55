// Points and normals as pairs, read through CGAL's property maps, meshed into
// a Surface_mesh with its vertex normals: no conversion loop.
//   example_pairs_with_property_maps POINTS.ply OUTPUT.off
#include <mlsurf/surface_reconstruction.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/read_points.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/property_map.h>

#include <cstdio>
#include <utility>
#include <vector>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point_with_normal = std::pair<Kernel::Point_3, Kernel::Vector_3>;
using Point_map = CGAL::First_of_pair_property_map<Point_with_normal>;
using Normal_map = CGAL::Second_of_pair_property_map<Point_with_normal>;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s POINTS OUTPUT.off\n", argv[0]);
    return 2;
  }
  std::vector<Point_with_normal> points;
  if (!CGAL::IO::read_points(argv[1], std::back_inserter(points),
                             CGAL::parameters::point_map(Point_map()).normal_map(Normal_map()))) {
    std::fprintf(stderr, "error: %s: cannot read points with normals\n", argv[1]);
    return 1;
  }
  Mesh mesh;
  auto vertex_normals = mesh.add_property_map<Mesh::Vertex_index, Kernel::Vector_3>("v:normal").first;
  try {
    mlsurf::Reconstruction_options options;
    options.mls.degree = 1;  // any of reconstruct_surface()'s options
    mlsurf::mls_surface_reconstruction(
        points, mesh, CGAL::parameters::point_map(Point_map()).normal_map(Normal_map()).vertex_normal_map(vertex_normals),
        options);
  } catch (const mlsurf::Error& e) {  // unusable input or options
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  if (!CGAL::IO::write_polygon_mesh(argv[2], mesh, CGAL::parameters::stream_precision(17))) {
    std::fprintf(stderr, "error: %s: cannot write\n", argv[2]);
    return 1;
  }
  const Kernel::Vector_3 n = vertex_normals[*mesh.vertices().begin()];
  std::printf("%zu vertices, %zu faces; the first vertex normal (%.3f, %.3f, %.3f)\n",
              std::size_t(mesh.number_of_vertices()), std::size_t(mesh.number_of_faces()), n.x(), n.y(), n.z());
  return 0;
}
