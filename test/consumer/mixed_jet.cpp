// One program that estimates normals with CGAL's jet fit itself and with
// mlsurf's: both hold instances of the same inline CGAL and Eigen templates,
// and the linker keeps one copy of each for both. Built with plain flags; the
// install test runs it under valgrind. It aborted with "double free" while
// the library was built with -march=native, and an AVX-512 instruction in the
// library stopped valgrind.
#include <mlsurf/normals.h>
#include <mlsurf/shapes.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/jet_estimate_normals.h>
#include <CGAL/property_map.h>

#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

int main() {
  mlsurf::Point_cloud cloud = mlsurf::sample_shape(*mlsurf::make_sphere(), {2000, 1});
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::vector<std::pair<Kernel::Point_3, Kernel::Vector_3>> points;
  for (const auto& p : cloud.points) points.emplace_back(Kernel::Point_3(p.x(), p.y(), p.z()), Kernel::Vector_3(0, 0, 0));
  CGAL::jet_estimate_normals<CGAL::Sequential_tag>(points, 12,
      CGAL::parameters::point_map(CGAL::First_of_pair_property_map<std::pair<Kernel::Point_3, Kernel::Vector_3>>())
          .normal_map(CGAL::Second_of_pair_property_map<std::pair<Kernel::Point_3, Kernel::Vector_3>>()));
  mlsurf::Normal_estimation_options options;
  options.method = mlsurf::Normal_estimation_options::Method::jet;
  mlsurf::estimate_normals(cloud, options);
  // Both estimate the sphere's radial directions, up to sign.
  std::size_t off = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i].first;
    const double r = std::sqrt(p.x() * p.x() + p.y() * p.y() + p.z() * p.z());
    const auto& a = points[i].second;
    const auto& b = cloud.normals[i];
    const double ca = std::abs(a * (p - CGAL::ORIGIN)) / r, cb = std::abs(b * (p - CGAL::ORIGIN)) / r;
    if (ca < 0.99 || cb < 0.99) ++off;
  }
  std::printf("%zu of %zu normals off the radial direction\n", off, points.size());
  return off == 0 ? 0 : 1;
}
