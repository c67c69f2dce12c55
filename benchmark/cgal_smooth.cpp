// CGAL's point-set smoothing, for doc/scans.md's measurement of whether it
// helps mlsurf on scans and for benchmark/smoothing.sh:
//   cgal_smooth IN.ply OUT.ply jet|jet-normals|bilateral [K=24] [ITERATIONS=2]
// jet: jet_smooth_point_set over K neighbours (points move, normals kept);
// jet-normals: the same, then jet_estimate_normals over K, each turned to
// agree with the input's; bilateral: bilateral_smooth_point_set,
// ITERATIONS times, sharpness 25°.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/read_points.h>
#include <CGAL/IO/write_points.h>
#include <CGAL/bilateral_smooth_point_set.h>
#include <CGAL/jet_estimate_normals.h>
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
  if (argc < 4 || (mode != "jet" && mode != "jet-normals" && mode != "bilateral")) {
    std::cerr << "usage: cgal_smooth IN.ply OUT.ply jet|jet-normals|bilateral [K=24] [ITERATIONS=2]\n";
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
  if (mode == "jet" || mode == "jet-normals") {
    CGAL::jet_smooth_point_set<CGAL::Sequential_tag>(points, k, maps);
    if (mode == "jet-normals") {
      std::vector<Kernel::Vector_3> given;
      for (const auto& [point, normal] : points) given.push_back(normal);
      CGAL::jet_estimate_normals<CGAL::Sequential_tag>(points, k, maps);
      for (std::size_t i = 0; i < points.size(); ++i)
        if (points[i].second * given[i] < 0) points[i].second = -points[i].second;
    }
  } else
    for (int i = 0; i < iterations; ++i)
      CGAL::bilateral_smooth_point_set<CGAL::Sequential_tag>(points, k, maps.sharpness_angle(25));
  for (auto& [point, normal] : points)
    if (const double length = std::sqrt(normal.squared_length()); length > 0) normal = normal / length;
  if (!CGAL::IO::write_points(argv[2], points, maps.stream_precision(17))) {
    std::cerr << "cgal_smooth: cannot write " << argv[2] << "\n";
    return 1;
  }
}
