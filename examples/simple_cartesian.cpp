// Points of CGAL::Simple_cartesian<double>, with no wrapper: the MLS function
// built from them through property maps, the mesh in the same kernel, and f
// evaluated at its vertices.
//   example_simple_cartesian POINTS.ply OUTPUT.off
#include <mlsurf/mls_implicit_function.h>
#include <mlsurf/surface_reconstruction.h>

#include <CGAL/IO/read_points.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/property_map.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

using Kernel = CGAL::Simple_cartesian<double>;
using Point_with_normal = std::pair<Kernel::Point_3, Kernel::Vector_3>;
using Point_map = CGAL::First_of_pair_property_map<Point_with_normal>;
using Normal_map = CGAL::Second_of_pair_property_map<Point_with_normal>;

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s POINTS OUTPUT.off\n", argv[0]);
    return 2;
  }
  std::vector<Point_with_normal> points;
  const auto maps = CGAL::parameters::point_map(Point_map()).normal_map(Normal_map());
  if (!CGAL::IO::read_points(argv[1], std::back_inserter(points), maps)) {
    std::fprintf(stderr, "error: %s: cannot read points with normals\n", argv[1]);
    return 1;
  }
  CGAL::Surface_mesh<Kernel::Point_3> mesh;
  const bool closed = mlsurf::mls_surface_reconstruction(points, mesh, maps);
  const mlsurf::Mls_implicit_function_3 f(points.begin(), points.end(), Point_map(), Normal_map());
  // The mesh's vertices lie on f's zero set, to within marching cubes' error.
  double worst = 0;
  for (auto v : mesh.vertices()) worst = std::max(worst, std::abs(f(mesh.point(v))));
  std::printf("%zu vertices, %s; |f| at the vertices at most %.3g (%.2g of the diagonal)\n",
              std::size_t(mesh.number_of_vertices()), closed ? "closed" : "not closed", worst, worst / f.diagonal());
  if (!CGAL::IO::write_polygon_mesh(argv[2], mesh, CGAL::parameters::stream_precision(17))) return 1;
  return closed && worst < 0.01 * f.diagonal() ? 0 : 1;
}
