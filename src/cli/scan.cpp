#include <mlsurf/error.h>
#include <mlsurf/io.h>
#include <mlsurf/virtual_scan.h>

#include "arguments.h"
#include "commands.h"

#include <cstdio>

namespace mlsurf::cli {

static const char* scan_help = R"(usage: mlsurf scan MESH -o POINTS.ply [options]

A virtual range scanner (after Berger et al. 2013). Each view casts a square
image of rays from a camera at the mesh (first hits only, so what no camera
sees stays unsampled, as in a real scan) and keeps the returns with a
scanner's defects. Writes the points and normals in OUTPUT's format; a .ply
also gets each point's view in an `int view` property. Lengths are fractions
of the mesh's bounding-box diagonal. The same options give the same points.

  --views K            K cameras evenly spread around the mesh (default 8)
  --cameras FILE       camera positions instead, one "x y z" per line (.xyz)
  --distance D         camera distance from the box's centre (default 1.5)
  --resolution N       rays per side of each range image (default 256)
  --noise X            noise along the ray, sigma = X x range (default 0.0005)
  --max-angle A        returns lost beyond A degrees of incidence (default 75)
  --misregistration M  each view moves rigidly by up to M (default 0.001)
  --outliers F         add F x the scanned count of uniform outliers (default 0)
  --exact-normals      the mesh's normals, not the range image's (5 x 5 plane
                       fits turned towards the camera, as a scanner gives them)
  --seed S             random seed (default 1)
)";

int scan_command(int argc, char** argv) {
  Arguments args("scan", argc, argv,
                 {"-o", "--output", "--views", "--cameras", "--distance", "--resolution", "--noise", "--max-angle",
                  "--misregistration", "--outliers", "--seed"},
                 {"--exact-normals"});
  if (args.help()) {
    std::fputs(scan_help, stdout);
    return 0;
  }
  const std::string output = point_cloud_output(args);
  Scan_options o;
  o.views = args.get_int("--views", o.views);
  o.distance = args.get_double("--distance", o.distance);
  o.resolution = args.get_int("--resolution", o.resolution);
  o.noise = args.get_double("--noise", o.noise);
  o.max_angle = args.get_double("--max-angle", o.max_angle);
  o.misregistration = args.get_double("--misregistration", o.misregistration);
  o.outlier_fraction = args.get_double("--outliers", o.outlier_fraction);
  o.exact_normals = args.has("--exact-normals");
  o.seed = std::uint64_t(args.get_int("--seed", 1));
  if (args.has("--cameras")) {
    if (args.has("--views")) throw Error("give --views or --cameras, not both");
    o.cameras = read_points(args.get("--cameras")).points;
  }
  o.validate();
  std::vector<std::pair<std::string, std::string>> inputs{{"mesh", args.positional(0, "MESH")}};
  if (args.has("--cameras")) inputs.emplace_back("--cameras file", args.get("--cameras"));
  require_distinct_files(inputs, {{"the output", output}});
  const Scan scan = scan_mesh(read_mesh(args.positional(0, "MESH")), o);
  const bool ply = is_point_path(output, true);
  write_points(output, scan.cloud.points, scan.cloud.normals, {}, ply ? scan.view : std::vector<std::int32_t>{});
  std::size_t grazing = 0;
  for (std::size_t d : scan.dropped_grazing) grazing += d;
  std::printf("%zu points from %zu views (%zu returns lost beyond %g degrees) -> %s\n", scan.cloud.size(),
              scan.cameras.size(), grazing, o.max_angle, output.c_str());
  return 0;
}

}  // namespace mlsurf::cli
