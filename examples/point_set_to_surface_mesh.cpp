// A CGAL::Point_set_3 with normals in, a CGAL::Surface_mesh out: the shape of
// CGAL's poisson_reconstruction_example.cpp, with mlsurf's MLS.
//   example_point_set_to_surface_mesh POINTS.ply OUTPUT.off
#include <mlsurf/surface_reconstruction.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/read_points.h>
#include <CGAL/Point_set_3.h>
#include <CGAL/Point_set_3/IO.h>
#include <CGAL/Surface_mesh.h>

#include <cstdio>
#include <fstream>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point_set = CGAL::Point_set_3<Kernel::Point_3, Kernel::Vector_3>;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s POINTS OUTPUT.off\n", argv[0]);
    return 2;
  }
  Point_set points;
  if (!CGAL::IO::read_point_set(argv[1], points)) {
    std::fprintf(stderr, "error: %s: cannot read a point set\n", argv[1]);
    return 1;
  }
  Mesh mesh;
  if (!mlsurf::mls_surface_reconstruction(points, mesh)) {  // normals from the set, or estimated
    std::fprintf(stderr, "error: the reconstruction is not a closed manifold\n");
    return 1;
  }
  if (!CGAL::IO::write_polygon_mesh(argv[2], mesh, CGAL::parameters::stream_precision(17))) {
    std::fprintf(stderr, "error: %s: cannot write\n", argv[2]);
    return 1;
  }
  std::printf("%zu points -> %zu vertices, %zu faces\n", points.size(), std::size_t(mesh.number_of_vertices()),
              std::size_t(mesh.number_of_faces()));
  return 0;
}
