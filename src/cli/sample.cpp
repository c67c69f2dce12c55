#include <mlsurf/error.h>
#include <mlsurf/io.h>
#include <mlsurf/mesh_sampling.h>

#include "arguments.h"
#include "commands.h"

#include <cstdio>

namespace mlsurf::cli {

static const char* sample_help = R"(usage: mlsurf sample MESH -n N -o OUTPUT.ply [options]

Draws N oriented points area-uniformly from a triangle mesh (.off, .obj,
.ply), with a fixed seed, and writes them in OUTPUT's format: binary PLY,
"x y z nx ny nz" lines (.xyz, .pts, .txt) or NOFF (.off). Lengths are
fractions of the mesh's bounding-box diagonal.

  -n N               number of points (default 100000)
  --seed S           random seed (default 1)
  --noise X          Gaussian position noise, sigma = X x diagonal
  --outliers F       replace a fraction F of the points by uniform points
  --nonuniform D     density falls to (1 - D) of its peak along the longest axis
  --holes K          remove the points inside K balls around random surface points
  --hole-radius R    their radius, R x diagonal (default 0.05)
  --normal-noise A   Gaussian normal noise, sigma = A degrees
  --flipped F        turn a fraction F of the normals around
)";

int sample_command(int argc, char** argv) {
  Arguments args("sample", argc, argv,
                 {"-n", "-o", "--output", "--seed", "--noise", "--outliers", "--nonuniform", "--holes",
                  "--hole-radius", "--normal-noise", "--flipped"},
                 {});
  if (args.help()) {
    std::fputs(sample_help, stdout);
    return 0;
  }
  const std::string output = point_cloud_output(args);
  Mesh_sample_options o;
  const int count = args.get_int("-n", 100000);
  if (count < 1) throw Error("-n must be positive");
  o.count = std::size_t(count);
  o.seed = std::uint64_t(args.get_int("--seed", 1));
  o.noise = args.get_double("--noise", 0);
  o.outlier_fraction = args.get_double("--outliers", 0);
  o.nonuniform = args.get_double("--nonuniform", 0);
  o.holes = args.get_int("--holes", 0);
  o.hole_radius = args.get_double("--hole-radius", o.hole_radius);
  o.normal_noise = args.get_double("--normal-noise", 0);
  o.flipped_fraction = args.get_double("--flipped", 0);
  o.validate();
  require_distinct_files({{"mesh", args.positional(0, "MESH")}}, {{"the output", output}});
  const Point_cloud cloud = sample_mesh(read_mesh(args.positional(0, "MESH")), o);
  write_points(output, cloud.points, cloud.normals);
  std::printf("%zu oriented points -> %s\n", cloud.size(), output.c_str());
  return 0;
}

}  // namespace mlsurf::cli
