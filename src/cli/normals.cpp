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
                     file's own: mean, median, 95th percentile, share flipped,
                     and the share flipped by orientation confidence (the
                     winding number's jump across each point: about 0.5
                     where its surroundings agree with it, negative where
                     they do not)
)";

// The flipped share in bands of orientation_confidence(): how far a user can
// trust the points the confidence rates high.
static void print_flips_by_confidence(const std::vector<Point>& points, const std::vector<Vector>& estimated,
                               const std::vector<Vector>& reference) {
  const std::vector<double> confidence = orientation_confidence(points, estimated);
  constexpr double edges[] = {0.0, 0.25, 0.5, 0.75};
  constexpr const char* labels[] = {"below 0", "0 to 0.25", "0.25 to 0.5", "0.5 to 0.75", "0.75 and up"};
  std::size_t count[5] = {0, 0, 0, 0, 0}, flipped[5] = {0, 0, 0, 0, 0};
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::size_t band = 0;
    while (band < 4 && confidence[i] >= edges[band]) ++band;
    ++count[band];
    flipped[band] += estimated[i] * reference[i] < 0;
  }
  std::printf("flipped by orientation confidence:");
  const char* separator = " ";
  for (std::size_t band = 0; band < 5; ++band) {
    if (!count[band]) continue;
    std::printf("%s%s: %.2f%% of %zu", separator, labels[band], 100.0 * double(flipped[band]) / double(count[band]),
                count[band]);
    separator = "; ";
  }
  std::printf("\n");
}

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
  Normal_estimation_options options = parse_normal_options(args, "--method");
  require_distinct_files({{"input", args.positional(0, "INPUT")}}, {{"the output", output}});
  Input input = load_input(args.positional(0, "INPUT"));
  const std::vector<Vector> original = input.cloud.normals;
  if (args.has("--compare") && original.empty()) throw Error("--compare needs an input that has normals");
  Progress_bar bar;
  options.progress = [&](double fraction) { return bar.update("normals", fraction); };
  const Normal_estimation_report report = estimate_normals(input.cloud, options);
  bar.finish();
  write_points(output, input.cloud.points, input.cloud.normals);
  std::printf("%zu normals estimated -> %s (", report.points, output.c_str());
  if (report.k) std::printf("%s, k = %d, ", Normal_estimation_options::method_name(report.method), report.k);
  std::printf("oriented by %s)", Normal_estimation_options::orientation_name(report.orientation));
  if (report.unoriented) std::printf(" (%zu left unoriented)", report.unoriented);
  std::printf("\n");
  if (args.has("--compare")) {
    const Normal_comparison c = compare_normals(input.cloud.normals, original);
    std::printf("angle to the file's normals: mean %.2f, median %.2f, 95th percentile %.2f degrees; %.2f%% flipped\n",
                c.mean, c.median, c.p95, 100 * c.flipped_fraction);
    print_flips_by_confidence(input.cloud.points, input.cloud.normals, original);
  }
  return 0;
}

}  // namespace mlsurf::cli
