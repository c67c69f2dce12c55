// Code that opens CGAL's namespace and mlsurf's at once, as CGAL users
// write, with a kernel of its own named as CGAL's examples name it: no name
// has two meanings (this file does not compile where one has).
#include <mlsurf/io.h>
#include <mlsurf/mesh_sampling.h>
#include <mlsurf/metrics.h>
#include <mlsurf/mls_implicit_function.h>
#include <mlsurf/normals.h>
#include <mlsurf/orient_normals.h>
#include <mlsurf/reconstruct.h>
#include <mlsurf/shapes.h>
#include <mlsurf/surface_reconstruction.h>
#include <mlsurf/virtual_scan.h>

#include <CGAL/Simple_cartesian.h>

#include <gtest/gtest.h>

using namespace CGAL;
using namespace mlsurf;

typedef Simple_cartesian<double> Kernel;
typedef Kernel::FT FT;

TEST(Namespaces, CgalsAndMlsurfsNamesLiveSideBySide) {
  const Point_cloud cloud = sample_shape(*make_sphere(), {2000, 7});
  const Mls_implicit_function_3 f(cloud);
  const Kernel::Point_3 outside(2, 0, 0);  // the user's kernel
  const Point_3<Epick> inside(0.5, 0, 0);  // CGAL's template, unqualified
  const FT value = f(outside);
  EXPECT_NEAR(value, 1.0, 0.05);
  EXPECT_LT(f(inside), 0);
  const Vector_3<Epick> towards(1, 0, 0);
  EXPECT_GT(f.gradient(Point(1, 0, 0)) * towards, 0.9);  // mlsurf's point
}
