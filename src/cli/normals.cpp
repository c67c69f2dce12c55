#include <mlsurf/error.h>
#include <mlsurf/io.h>
#include <mlsurf/normals.h>

#include "arguments.h"
#include "commands.h"
#include "run_options.h"

#include <cstdio>

namespace mlsurf::cli {

static const char* normals_help = R"(usage: mlsurf normals INPUT -o OUTPUT.ply [options]

Estimates an oriented unit normal per point and writes the points with their
new normals in OUTPUT's format: binary PLY, "x y z nx ny nz" lines (.xyz,
.pts, .txt) or NOFF (.off).

)";

static const char* compare_help = R"(  --compare          print the angles between the estimated normals and the
                     file's own: mean, median, 95th percentile, share flipped
)";

int normals_command(int argc, char** argv) {
  std::set<std::string> values = normal_value_options("--method");
  values.insert({"-o", "--output"});
  Arguments args("normals", argc, argv, values, {"--compare"});
  if (args.help()) {
    std::fputs(normals_help, stdout);
    std::fputs(normal_options_help("--method").c_str(), stdout);
    std::fputs(compare_help, stdout);
    return 0;
  }
  const std::string output = point_cloud_output(args);
  const Normal_estimation_options options = parse_normal_options(args, "--method");
  require_distinct_files({{"input", args.positional(0, "INPUT")}}, {{"the output", output}});
  Input input = load_input(args.positional(0, "INPUT"));
  const std::vector<Vector> original = input.cloud.normals;
  if (args.has("--compare") && original.empty()) throw Error("--compare needs an input that has normals");
  const Normal_estimation_report report = estimate_normals(input.cloud, options);
  write_points(output, input.cloud.points, input.cloud.normals);
  std::printf("%zu normals estimated -> %s", report.points, output.c_str());
  if (report.unoriented) std::printf(" (%zu left unoriented)", report.unoriented);
  std::printf("\n");
  if (args.has("--compare")) {
    const Normal_comparison c = compare_normals(input.cloud.normals, original);
    std::printf("angle to the file's normals: mean %.2f, median %.2f, 95th percentile %.2f degrees; %.2f%% flipped\n",
                c.mean, c.median, c.p95, 100 * c.flipped_fraction);
  }
  return 0;
}

}  // namespace mlsurf::cli
