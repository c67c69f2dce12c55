#include <mlsurf/error.h>
#include <mlsurf/internal/statistics.h>
#include <mlsurf/io.h>
#include <mlsurf/point_index.h>
#include <mlsurf/projection.h>

#include "arguments.h"
#include "commands.h"
#include "projection_arguments.h"

#include <chrono>
#include <cmath>
#include <cstdio>

namespace mlsurf::cli {

static const char* resample_help = R"(usage: mlsurf resample INPUT -o OUTPUT (--spacing L | --upsample K) [options]

New points on the MLS surface of INPUT's points, evenly about a spacing
apart: the input's points are projected onto the surface (Levin's
projection by default), candidates are laid on each one's tangent plane, a
Poisson-disk thinning keeps those no closer than 0.85 spacings to one kept
before, and the kept ones are projected. Writes them with their normals in OUTPUT's format and prints their
nearest-neighbour spacing: mean, spread, smallest and largest.

  -o, --output FILE  the new points (required)
  --spacing L        the spacing (s = x the input's mean spacing, the
                     default unit; d = x diagonal; a = absolute)
  --upsample K       about K times as many points as the input: the spacing
                     that gives them on the input's surface area
)";

int resample_command(int argc, char** argv) {
  std::set<std::string> values = projection_value_options();
  values.insert({"-o", "--output", "--spacing", "--upsample"});
  Arguments args("resample", argc, argv, values, {});
  if (args.help()) {
    std::fputs(resample_help, stdout);
    std::fputs(projection_options_help(), stdout);
    return 0;
  }
  const std::string output = point_cloud_output(args);
  if (args.has("--spacing") == args.has("--upsample")) throw Error("give one of --spacing L or --upsample K");
  const Projection_options options = parse_projection_options(args);
  const double upsample = args.get_double("--upsample", 1);
  if (!(upsample > 0) || !(upsample <= 1000)) throw Error("--upsample must lie in (0, 1000]");
  require_distinct_files({{"input", args.positional(0, "INPUT")}}, {{"the output", output}});
  const Input input = load_input(args.positional(0, "INPUT"));
  Resampling_target target;
  if (args.has("--spacing")) {
    const Cloud_statistics stats = compute_statistics(input.cloud, Point_index(input.cloud.points));
    target.spacing = Relative_length::parse(args.get("--spacing")).resolve(stats.mean_spacing, stats.diagonal);
  } else {
    target.count = std::size_t(std::llround(upsample * double(input.cloud.size())));
  }
  const auto start = std::chrono::steady_clock::now();
  const Resampling r = resample_point_set(input.cloud, target, options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (r.cloud.size() < 2) throw Error("the resampling kept fewer than two points: give a smaller --spacing");
  write_points(output, r.cloud.points, r.cloud.normals);
  const Spacing_statistics s = spacing_statistics(Point_index(r.cloud.points));
  std::printf("%zu points (of %zu candidates, %s) in %.2f s -> %s\n", r.cloud.size(), r.candidates,
              options.method_name().c_str(), seconds, output.c_str());
  std::printf("spacing: asked %.4g; mean %.4g, spread %.1f%%, smallest %.4g, largest %.4g (%.2fx the asked)\n",
              r.spacing, s.mean, 100 * s.deviation / s.mean, s.smallest, s.largest, s.largest / r.spacing);
  return 0;
}

}  // namespace mlsurf::cli
