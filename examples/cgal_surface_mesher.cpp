// Meshes the MLS function with CGAL's own surface mesher instead of marching
// cubes: Mls_implicit_function_3 models CGAL's ImplicitFunction.
//   example_cgal_surface_mesher INPUT.off OUTPUT.off
#include <mlsurf/error.h>
#include <mlsurf/io.h>
#include <mlsurf/mls_implicit_function.h>

#include <CGAL/Complex_2_in_triangulation_3.h>
#include <CGAL/IO/facets_in_complex_2_to_triangle_mesh.h>
#include <CGAL/Implicit_surface_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_default_triangulation_3.h>
#include <CGAL/make_surface_mesh.h>

#include <cstdio>
#include <fstream>

using Tr = CGAL::Surface_mesh_default_triangulation_3;
using GT = Tr::Geom_traits;

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s INPUT OUTPUT.off\n", argv[0]);
    return 2;
  }
  try {
    const mlsurf::Point_cloud cloud = mlsurf::read_points(argv[1]);
    const mlsurf::Mls_implicit_function_3 f(cloud);
    // The mesher needs a bounding sphere whose centre is inside (f < 0) and
    // which still holds the data and its support.
    const GT::Point_3 centre = f.get_inner_point();
    const double radius = f.diagonal() + 2 * f.support_radius();
    CGAL::Implicit_surface_3<GT, mlsurf::Mls_implicit_function_3> surface(f, GT::Sphere_3(centre, radius * radius),
                                                                          1e-6);
    const double spacing = f.mean_spacing();  // mesh sizes relative to the data
    CGAL::Surface_mesh_default_criteria_3<Tr> criteria(30.0, 2 * spacing, 0.5 * spacing);
    Tr triangulation;
    CGAL::Complex_2_in_triangulation_3<Tr> complex(triangulation);
    CGAL::make_surface_mesh(complex, surface, criteria, CGAL::Manifold_tag());
    CGAL::Surface_mesh<GT::Point_3> mesh;
    CGAL::facets_in_complex_2_to_triangle_mesh(complex, mesh);
    std::ofstream out(argv[2]);
    if (!CGAL::IO::write_OFF(out, mesh)) throw mlsurf::Error(std::string(argv[2]) + ": cannot write");
    std::printf("%zu vertices, %zu faces\n", std::size_t(mesh.number_of_vertices()), std::size_t(mesh.number_of_faces()));
    return 0;
  } catch (const mlsurf::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
