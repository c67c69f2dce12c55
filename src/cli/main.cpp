// mlsurf: the command-line tool. Each subcommand lives in its own file.
#include <mlsurf/error.h>
#include <mlsurf/io.h>

#include <mlsurf/internal/site_kernel_table.h>
#include "commands.h"
#include "huge_pages.h"
#include "viewer_process.h"

#include <CGAL/version.h>
#include <Eigen/Core>
#include <boost/version.hpp>

#include <cstdio>
#include <cstring>
#include <new>
#include <string>

namespace {

const char* usage = R"(usage: mlsurf <command> [options]

Surface reconstruction from point clouds with moving least squares.

commands:
  info FILE                 what a point cloud holds: count, bounds, spacing, noise, normals
  reconstruct FILE -o MESH  MLS implicit function + marching cubes -> watertight mesh
  normals FILE -o PLY       estimate and orient normals (PCA or jet, MST orientation)
  sample MESH -n N -o PLY   oriented area-uniform samples of a mesh, with optional defects
  scan MESH -o PLY          a virtual multi-view range scan of a mesh: noise, occlusion, misregistration
  smooth FILE -o PLY        every point projected onto the MLS surface (Levin's projection)
  resample FILE -o PLY      new, evenly spaced points on the MLS surface (--spacing L or --upsample K)
  metrics MESH REFERENCE    accuracy, completeness, Chamfer, Hausdorff, F-score against a reference
  compare INPUT             several methods (MLS, Poisson) on one input: meshes + Markdown/JSON report
  view [INPUT]              interactive viewer: points, constraints, grid, mesh; --screenshot for a PNG

INPUT may also be builtin:sphere, builtin:torus or builtin:box (optionally
builtin:NAME:COUNT), a sample of an analytic shape with a known surface.
Run 'mlsurf <command> --help' for a command's options; 'mlsurf --version'
prints the version, the CGAL, Eigen and Boost it was built with, and the
instruction set its vectorised kernels use on this CPU.

mlsurf restarts itself once with GLIBC_TUNABLES=glibc.malloc.hugetlb=1, so
that its large allocations get transparent huge pages (a fifth faster on
large inputs); it leaves a GLIBC_TUNABLES you set alone (set it empty to opt out).
)";

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && !std::strcmp(argv[1], "view")) {  // the viewer's own program, before the huge-page restart
    try {
      mlsurf::cli::exec_viewer(argc - 2, argv + 2);
    } catch (const mlsurf::Error& e) {
      std::fprintf(stderr, "mlsurf view: error: %s\n", e.what());
      return 1;
    }
  }
  mlsurf::cli::use_huge_pages(argv);
  mlsurf::remove_unfinished_outputs_on_signals();  // Ctrl-C or a kill leaves no partial file
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "help")) {
    std::fputs(usage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  if (!std::strcmp(argv[1], "--version") || !std::strcmp(argv[1], "version")) {
    std::printf("mlsurf %s (CGAL %s, Eigen %d.%d.%d, Boost %d.%d.%d; site kernels: %s)\n", MLSURF_VERSION,
                CGAL_VERSION_STR, EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION,
                BOOST_VERSION / 100000, BOOST_VERSION / 100 % 1000, BOOST_VERSION % 100,
                mlsurf::internal::site_kernels().instruction_set);
    return 0;
  }
  const std::string command = argv[1];
  try {
    if (command == "info") return mlsurf::cli::info_command(argc - 2, argv + 2);
    if (command == "reconstruct") return mlsurf::cli::reconstruct_command(argc - 2, argv + 2);
    if (command == "normals") return mlsurf::cli::normals_command(argc - 2, argv + 2);
    if (command == "sample") return mlsurf::cli::sample_command(argc - 2, argv + 2);
    if (command == "smooth") return mlsurf::cli::smooth_command(argc - 2, argv + 2);
    if (command == "resample") return mlsurf::cli::resample_command(argc - 2, argv + 2);
    if (command == "scan") return mlsurf::cli::scan_command(argc - 2, argv + 2);
    if (command == "metrics") return mlsurf::cli::metrics_command(argc - 2, argv + 2);
    if (command == "compare") return mlsurf::cli::compare_command(argc - 2, argv + 2);
    std::fprintf(stderr, "mlsurf: unknown command '%s'\n\n%s", command.c_str(), usage);
    return 2;
  } catch (const mlsurf::Error& e) {
    std::fprintf(stderr, "mlsurf %s: error: %s\n", command.c_str(), e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "\nmlsurf %s: error: out of memory; try a lower --resolution\n", command.c_str());
    return 1;
  }
}
