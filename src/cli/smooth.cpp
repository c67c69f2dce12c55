#include <mlsurf/error.h>
#include <mlsurf/io.h>
#include <mlsurf/projection.h>

#include "arguments.h"
#include "commands.h"
#include "projection_arguments.h"

#include <chrono>
#include <cstdio>

namespace mlsurf::cli {

static const char* smooth_help = R"(usage: mlsurf smooth INPUT -o OUTPUT [options]

Moves every point of INPUT onto the MLS surface of the points (Levin's
projection by default) and writes them with their normals in OUTPUT's
format: binary PLY, "x y z nx ny nz" lines (.xyz, .pts, .txt) or NOFF (.off).
The normals are the surface's, on the side of the input's normals where it
has them, oriented by a spanning tree where it has none.

  -o, --output FILE  the smoothed points (required)
  --keep-normals     keep the input's normals instead
)";

int smooth_command(int argc, char** argv) {
  std::set<std::string> values = projection_value_options();
  values.insert({"-o", "--output"});
  Arguments args("smooth", argc, argv, values, {"--keep-normals"});
  if (args.help()) {
    std::fputs(smooth_help, stdout);
    std::fputs(projection_options_help(), stdout);
    return 0;
  }
  const std::string output = point_cloud_output(args);
  const Projection_options options = parse_projection_options(args);
  require_distinct_files({{"input", args.positional(0, "INPUT")}}, {{"the output", output}});
  const Input input = load_input(args.positional(0, "INPUT"));
  const auto start = std::chrono::steady_clock::now();
  const Smoothing result = smooth_point_set(input.cloud, options, args.has("--keep-normals"));
  const Point_cloud& smoothed = result.cloud;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_points(output, smoothed.points, smoothed.normals);
  double moved = 0;
  for (std::size_t i = 0; i < smoothed.size(); ++i)
    moved += std::sqrt((smoothed.points[i] - input.cloud.points[i]).squared_length());
  std::printf("%zu points projected (%s, radius %.6g) in %.2f s, mean move %.3g -> %s\n", smoothed.size(),
              options.method_name().c_str(), result.radius, seconds, moved / double(smoothed.size()), output.c_str());
  if (result.support_trials.size() > 1) {
    std::printf("support: widened from the noise rule's while Stein's risk estimate fell: tried");
    for (const Support_trial& t : result.support_trials) std::printf(" %.4g", t.radius);
    std::printf(", kept %.4g\n", result.radius);
  }
  if (result.unsupported)
    std::printf("%zu points had too few neighbours and stayed where they were\n", result.unsupported);
  if (input.shape) {
    double before = 0, after = 0;
    for (std::size_t i = 0; i < smoothed.size(); ++i) {
      before += std::abs(input.shape->signed_distance(input.cloud.points[i]));
      after += std::abs(input.shape->signed_distance(smoothed.points[i]));
    }
    std::printf("distance to the exact %s: mean %.3g before, %.3g after\n", input.shape->name().c_str(),
                before / double(smoothed.size()), after / double(smoothed.size()));
  }
  return 0;
}

}  // namespace mlsurf::cli
