// Reconstructs a watertight mesh from an oriented point cloud file.
//   example_reconstruct_file INPUT.off OUTPUT.ply
#include <mlsurf/error.h>
#include <mlsurf/io.h>
#include <mlsurf/reconstruct.h>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s INPUT OUTPUT.ply\n", argv[0]);
    return 2;
  }
  try {
    const mlsurf::Point_cloud cloud = mlsurf::read_points(argv[1]);
    mlsurf::Reconstruction_options options;  // every default follows the data's scale
    options.mls.method = mlsurf::Mls_options::Method::constraint;
    const mlsurf::Reconstruction result = mlsurf::reconstruct_surface(cloud, options);
    mlsurf::write_mesh(argv[2], result.mesh);
    std::printf("%zu points -> %zu triangles: %s (%.2f s)\n", cloud.size(), result.mesh.triangles.size(),
                result.report.topology.summary().c_str(), result.report.total_seconds());
    return 0;
  } catch (const mlsurf::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
