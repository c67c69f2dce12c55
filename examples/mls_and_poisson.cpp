// mlsurf's MLS next to CGAL's Poisson on the same CGAL::Point_set_3: both
// meshes, their volumes and areas.
//   example_mls_and_poisson POINTS.ply
#include <mlsurf/surface_reconstruction.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/read_points.h>
#include <CGAL/Point_set_3.h>
#include <CGAL/Point_set_3/IO.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/compute_average_spacing.h>
#include <CGAL/poisson_surface_reconstruction.h>

#include <cmath>
#include <cstdio>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point_set = CGAL::Point_set_3<Kernel::Point_3, Kernel::Vector_3>;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

int main(int argc, char** argv) {
  Point_set points;
  if (argc != 2 || !CGAL::IO::read_point_set(argv[1], points) || !points.has_normal_map()) {
    std::fprintf(stderr, "usage: %s POINTS (with normals)\n", argv[0]);
    return 2;
  }
  Mesh mls, poisson;
  const bool mls_closed = mlsurf::mls_surface_reconstruction(points, mls);
  const double spacing = CGAL::compute_average_spacing<CGAL::Sequential_tag>(
      points, 6, CGAL::parameters::point_map(points.point_map()));
  const bool poisson_done = CGAL::poisson_surface_reconstruction_delaunay(
      points.begin(), points.end(), points.point_map(), points.normal_map(), poisson, spacing);
  if (!mls_closed || !poisson_done || !CGAL::is_closed(poisson)) {
    std::fprintf(stderr, "error: a reconstruction is not closed\n");
    return 1;
  }
  const double mls_volume = PMP::volume(mls), poisson_volume = PMP::volume(poisson);
  std::printf("MLS:     %zu faces, area %.5g, volume %.5g\n", std::size_t(mls.number_of_faces()), PMP::area(mls),
              mls_volume);
  std::printf("Poisson: %zu faces, area %.5g, volume %.5g\n", std::size_t(poisson.number_of_faces()),
              PMP::area(poisson), poisson_volume);
  return std::abs(mls_volume - poisson_volume) < 0.05 * poisson_volume ? 0 : 1;
}
