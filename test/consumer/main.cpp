// Reconstructs a built-in sphere sample through the installed library.
#include <mlsurf/reconstruct.h>
#include <mlsurf/shapes.h>

#include <cstdio>

int main() {
  const mlsurf::Point_cloud cloud = mlsurf::sample_shape(*mlsurf::make_sphere(), {2000, 1});
  const mlsurf::Reconstruction r = mlsurf::reconstruct_surface(cloud);
  std::printf("%zu triangles, %s\n", r.mesh.triangles.size(), r.report.topology.summary().c_str());
  return r.report.topology.watertight() ? 0 : 1;
}
