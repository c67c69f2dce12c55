// The MLS function as the domain of CGAL's Mesh_3: a tetrahedral mesh of the
// solid it bounds (Labeled_mesh_domain_3::create_implicit_mesh_domain).
//   example_tetrahedral_mesh POINTS.ply OUTPUT.mesh
#include <mlsurf/error.h>
#include <mlsurf/io.h>
#include <mlsurf/mls_implicit_function.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/File_medit.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/make_mesh_3.h>

#include <cstdio>
#include <fstream>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Domain = CGAL::Labeled_mesh_domain_3<Kernel>;
using Triangulation = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using Complex = CGAL::Mesh_complex_3_in_triangulation_3<Triangulation>;
using Criteria = CGAL::Mesh_criteria_3<Triangulation>;

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s POINTS OUTPUT.mesh\n", argv[0]);
    return 2;
  }
  try {
    const mlsurf::Mls_implicit_function_3 f(mlsurf::read_points(argv[1]));
    const Domain domain = Domain::create_implicit_mesh_domain(f, f.bounding_sphere(),
                                                              CGAL::parameters::relative_error_bound = 1e-6);
    const double size = 0.03 * f.diagonal();  // element sizes relative to the data
    const Criteria criteria(CGAL::parameters::facet_angle = 25, CGAL::parameters::facet_size = size,
                            CGAL::parameters::facet_distance = 0.1 * size, CGAL::parameters::cell_radius_edge_ratio = 3,
                            CGAL::parameters::cell_size = size);
    const Complex complex = CGAL::make_mesh_3<Complex>(domain, criteria);
    std::ofstream out(argv[2]);
    CGAL::IO::output_to_medit(out, complex);
    std::printf("%zu tetrahedra, %zu boundary facets\n", std::size_t(complex.number_of_cells_in_complex()),
                std::size_t(complex.number_of_facets_in_complex()));
    return out && complex.number_of_cells_in_complex() > 0 ? 0 : 1;
  } catch (const mlsurf::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
