// The resident memory of the fit's largest parts, each built alone on one
// cloud: the kd-tree of the points, the winding number's tree, and the cell
// index of the constraint sites (doc/performance.md, "Memory").
//
//   memory_parts POINTS.ply
#include <mlsurf/constraints.h>
#include <mlsurf/io.h>
#include <mlsurf/point_index.h>
#include <mlsurf/internal/cell_index.h>
#include <mlsurf/internal/peak_memory.h>
#include <mlsurf/internal/winding_number.h>

#include <cstdio>
#include <memory>

namespace {

// The process's resident memory in MiB, after handing freed heap back.
double resident_mib() {
  mlsurf::release_free_memory();
  return double(mlsurf::resident_memory_bytes()) / 1048576.0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: memory_parts POINTS (with normals)\n");
    return 2;
  }
  using namespace mlsurf;
  const Point_cloud cloud = read_points(argv[1]);
  std::printf("%zu points\n", cloud.size());
  double before = resident_mib();
  const auto index = std::make_unique<Point_index>(cloud.points);
  std::printf("kd-tree of the points (with its copy of them): %.0f MiB\n", resident_mib() - before);
  const std::vector<double> kth = kth_neighbour_distances(*index, internal::Winding_number::area_neighbours);
  before = resident_mib();
  const auto winding = std::make_unique<internal::Winding_number>(cloud.points, cloud.normals, kth);
  std::printf("winding number's tree: %.0f MiB\n", resident_mib() - before);
  const Constraint_set constraints = build_constraints(cloud, *index, 0.01 * mean_spacing(*index));
  before = resident_mib();
  const auto cells = std::make_unique<internal::Cell_index>(constraints.positions, 3 * mean_spacing(*index));
  std::printf("cell index of the %zu constraint sites: %.0f MiB\n", constraints.size(), resident_mib() - before);
}
