// CGAL's point-set smoothing as a pre-pass, for doc/scans.md's measurement
// of whether it helps mlsurf on scans:
//   cgal_smooth IN.ply OUT.ply jet|bilateral [K=24] [ITERATIONS=2]
// jet: jet_smooth_point_set over K neighbours (points move, normals kept);
// bilateral: bilateral_smooth_point_set, ITERATIONS times, sharpness 25°.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/read_points.h>
#include <CGAL/IO/write_points.h>
#include <CGAL/bilateral_smooth_point_set.h>
#include <CGAL/jet_smooth_point_set.h>
#include <CGAL/property_map.h>

#include <cmath>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point_with_normal = std::pair<Kernel::Point_3, Kernel::Vector_3>;

int main(int argc, char** argv) {
  const std::string mode = argc > 3 ? argv[3] : "";
  if (argc < 4 || (mode != "jet" && mode != "bilateral")) {
    std::cerr << "usage: cgal_smooth IN.ply OUT.ply jet|bilateral [K=24] [ITERATIONS=2]\n";
    return 2;
  }
  const unsigned k = argc > 4 ? unsigned(std::stoul(argv[4])) : 24;
  const int iterations = argc > 5 ? std::stoi(argv[5]) : 2;
  const auto maps = CGAL::parameters::point_map(CGAL::First_of_pair_property_map<Point_with_normal>())
                        .normal_map(CGAL::Second_of_pair_property_map<Point_with_normal>());
  std::vector<Point_with_normal> points;
  if (!CGAL::IO::read_points(argv[1], std::back_inserter(points), maps) || points.empty()) {
    std::cerr << "cgal_smooth: cannot read oriented points from " << argv[1] << "\n";
    return 1;
  }
  if (mode == "jet")
    CGAL::jet_smooth_point_set<CGAL::Sequential_tag>(points, k, maps);
  else
    for (int i = 0; i < iterations; ++i)
      CGAL::bilateral_smooth_point_set<CGAL::Sequential_tag>(points, k, maps.sharpness_angle(25));
  for (auto& [point, normal] : points)
    if (const double length = std::sqrt(normal.squared_length()); length > 0) normal = normal / length;
  if (!CGAL::IO::write_points(argv[2], points, maps.stream_precision(17))) {
    std::cerr << "cgal_smooth: cannot write " << argv[2] << "\n";
    return 1;
  }
}
