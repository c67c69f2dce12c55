#include <mlsurf/point_index.h>
#include <mlsurf/scale_estimation.h>
#include <mlsurf/internal/statistics.h>

#include "arguments.h"
#include "commands.h"

#include <cmath>
#include <cstdio>

namespace mlsurf::cli {

static const char* info_help = R"(usage: mlsurf info INPUT

Prints what a point cloud holds: point count, bounding box and its diagonal,
mean nearest-neighbour spacing, the noise level (see below), whether normals
are present and unit length, and how many points are duplicates.

The noise is the median, over up to 4000 points, of the scatter left by a
quadric fitted to each point's 96 nearest neighbours: about the sigma of
Gaussian noise on a smooth surface. Where that scatter grows more than
twofold from 24 to 96 neighbours it is the shape's, not noise (an exact
sample), and info says so; reconstruct picks its method and radius from it.

INPUT is a .off, .obj, .ply or .xyz file, or builtin:NAME[:COUNT] for a
sample of an analytic shape (sphere, torus, box; 20000 points by default).
)";

int info_command(int argc, char** argv) {
  Arguments args("info", argc, argv, {}, {});
  if (args.help()) {
    std::fputs(info_help, stdout);
    return 0;
  }
  const Input input = load_input(args.positional(0, "INPUT"));
  const Point_cloud& cloud = input.cloud;
  const Point_index index(cloud.points);
  const Cloud_statistics s = compute_statistics(cloud, index);
  std::printf("file:          %s\n", input.name.c_str());
  std::printf("points:        %zu\n", s.points);
  std::printf("bounding box:  [%g, %g, %g] - [%g, %g, %g]\n", s.bbox.xmin(), s.bbox.ymin(), s.bbox.zmin(),
              s.bbox.xmax(), s.bbox.ymax(), s.bbox.zmax());
  std::printf("diagonal:      %g\n", s.diagonal);
  std::printf("mean spacing:  %g (mean nearest-neighbour distance)\n", s.mean_spacing);
  const Noise_estimate noise = estimate_noise(index);
  if (noise.is_noise())
    std::printf("noise:         %g (%.2f spacings, %.3g%% of the diagonal; the scatter grows %.2fx from %zu to %zu neighbours)\n",
                noise.sigma, noise.sigma / s.mean_spacing, 100 * noise.sigma / s.diagonal, noise.growth(),
                Noise_estimate::small_k, Noise_estimate::large_k);
  else if (noise.growth() == 0)
    std::printf("noise:         not read (it takes more than %zu points)\n", Noise_estimate::large_k);
  else
    std::printf("noise:         none found (the scatter grows %.2fx from %zu to %zu neighbours: the shape's, not noise)\n",
                noise.growth(), Noise_estimate::small_k, Noise_estimate::large_k);
  if (!s.has_normals) std::printf("normals:       none\n");
  else if (s.invalid_normals == 0) std::printf("normals:       present, all unit length (normalised on load)\n");
  else
    std::printf("normals:       present; %zu missing, zero or non-finite (the rest normalised on load)\n",
                s.invalid_normals);
  std::printf("duplicates:    %zu\n", s.duplicates);
  return 0;
}

}  // namespace mlsurf::cli
