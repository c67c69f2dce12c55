#include <mlsurf/error.h>
#include <mlsurf/io.h>
#include <mlsurf/normals.h>

#include "arguments.h"
#include "commands.h"

#include <cstdio>
#include <sstream>

namespace mlsurf::cli {

static const char* normals_help = R"(usage: mlsurf normals INPUT -o OUTPUT.ply [options]

Estimates an oriented unit normal per point and writes the points with their
new normals in OUTPUT's format: binary PLY, "x y z nx ny nz" lines (.xyz,
.pts, .txt) or NOFF (.off).

  --method M         pca (default) or jet (local quadric fit)
  --k K              neighbours per point (default 12)
  --orient O         mst (default): spanning tree over the neighbour graph,
                     with edges that leave the tangent planes penalised;
                     cgal-mst: CGAL's mst_orient_normals; viewpoint X,Y,Z:
                     towards a scanner position; reference: agree with the
                     file's own normals; none
  --compare          print the angles between the estimated normals and the
                     file's own: mean, median, 95th percentile, share flipped
)";

Normal_estimation_options parse_normal_options(const Arguments& args, const std::string& method_option) {
  Normal_estimation_options o;
  if (args.has(method_option)) o.method = Normal_estimation_options::parse_method(args.get(method_option));
  o.k = args.get_int("--k", o.k);
  if (args.has("--orient")) o.orientation = Normal_estimation_options::parse_orientation(args.get("--orient"));
  if (o.orientation == Normal_estimation_options::Orientation::viewpoint) {
    if (!args.has("--viewpoint")) throw Error("--orient viewpoint needs --viewpoint X,Y,Z");
    std::stringstream s(args.get("--viewpoint"));
    double c[3];
    char comma1 = 0, comma2 = 0;
    if (!(s >> c[0] >> comma1 >> c[1] >> comma2 >> c[2]) || comma1 != ',' || comma2 != ',' || !s.eof())
      throw Error("bad --viewpoint '" + args.get("--viewpoint") + "'; give X,Y,Z");
    o.viewpoint = Point_3(c[0], c[1], c[2]);
  }
  o.validate();
  return o;
}

int normals_command(int argc, char** argv) {
  Arguments args("normals", argc, argv, {"-o", "--output", "--method", "--k", "--orient", "--viewpoint"},
                 {"--compare"});
  if (args.help()) {
    std::fputs(normals_help, stdout);
    return 0;
  }
  const std::string output = point_cloud_output(args);
  const Normal_estimation_options options = parse_normal_options(args, "--method");
  require_distinct_files({{"input", args.positional(0, "INPUT")}}, {{"the output", output}});
  Input input = load_input(args.positional(0, "INPUT"));
  const std::vector<Vector_3> original = input.cloud.normals;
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
