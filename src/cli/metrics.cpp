#include <mlsurf/error.h>
#include <mlsurf/io.h>
#include <mlsurf/mesh_topology.h>
#include <mlsurf/metrics.h>

#include "arguments.h"
#include "commands.h"

#include <cstdio>

namespace mlsurf::cli {

static const char* metrics_help = R"(usage: mlsurf metrics RECONSTRUCTION REFERENCE [options]

Compares a reconstructed mesh with a reference mesh (.off, .obj, .ply).
Both are sampled area-uniformly; each sample's exact distance to the other
mesh's triangles comes from a CGAL AABB tree.

  accuracy      reconstruction -> reference: mean, RMS, max
  completeness  reference -> reconstruction
  Chamfer L1    (mean accuracy + mean completeness) / 2
  Chamfer L2    (mean squared accuracy + mean squared completeness) / 2
  Hausdorff     the larger one-sided max
  normal consistency  mean |n . n'| with the closest triangle, both ways
  F-score       at tau = 0.5%, 1%, 2% of the reference's longest bbox side
  floor         the reference against a resampling of itself, sample to
                sample: differences below it are sampling noise
It also prints the reconstruction's topology and its self-intersections
(CGAL Polygon_mesh_processing).

  --points      RECONSTRUCTION is a point cloud (a smoothing, a
                resampling): each point's exact distance to REFERENCE's
                triangles (mean, RMS, max) and the mean angle of its
                normals to theirs
  --samples N   samples per surface (default 100000)
  --seed S      sampling seed (default 2)
  --no-floor    skip the floor
  --json FILE   write everything as JSON
  --threads T   worker threads (default 0: all cores)
)";

void print_metrics(const Surface_metrics& m, const char* label) {
  std::printf("%s (%s, %zu samples per surface, reference size %g):\n", label, m.distance.c_str(), m.samples,
              m.reference_size);
  std::printf("  accuracy      mean %.4g  rms %.4g  max %.4g\n", m.accuracy.mean, m.accuracy.rms, m.accuracy.max);
  std::printf("  completeness  mean %.4g  rms %.4g  max %.4g\n", m.completeness.mean, m.completeness.rms,
              m.completeness.max);
  std::printf("  Chamfer L1 %.4g  Chamfer L2 %.4g  Hausdorff %.4g  normal consistency %.4f (oriented %.4f / %.4f)\n",
              m.chamfer_l1, m.chamfer_l2, m.hausdorff, m.normal_consistency, m.accuracy.oriented_normal_consistency,
              m.completeness.oriented_normal_consistency);
  for (const F_score& f : m.f_scores)
    std::printf("  F-score at %.1f%% (tau %.4g): %.4f (precision %.4f, recall %.4f)\n", 100 * f.fraction, f.tau, f.f,
                f.precision, f.recall);
}

int metrics_command(int argc, char** argv) {
  Arguments args("metrics", argc, argv, {"--samples", "--seed", "--json", "--threads"}, {"--no-floor", "--points"});
  if (args.help()) {
    std::fputs(metrics_help, stdout);
    return 0;
  }
  Metric_options options;
  const int samples = args.get_int("--samples", int(options.samples));
  if (samples < 100) throw Error("--samples must be at least 100");
  options.samples = std::size_t(samples);
  options.seed = std::uint64_t(args.get_int("--seed", int(options.seed)));
  options.threads = args.get_int("--threads", 0);
  if (options.threads < 0 || options.threads > max_threads)
    throw Error("--threads must be 0 (all cores) or 1.." + std::to_string(max_threads));
  options.validate();
  if (args.has("--json"))
    require_distinct_files({{"reconstruction", args.positional(0, "RECONSTRUCTION")},
                            {"reference", args.positional(1, "REFERENCE")}},
                           {{"--json", args.get("--json")}});
  if (args.has("--points")) {
    const Point_cloud points = read_points(args.positional(0, "RECONSTRUCTION"));
    const Triangle_mesh reference = read_mesh(args.positional(1, "REFERENCE"));
    if (args.positionals().size() > 2) throw Error("give two files: POINTS REFERENCE (see --help)");
    const Point_set_distance d = point_set_distance(points, reference, options.threads);
    std::printf("points: %zu; distance to the reference: mean %.4g, rms %.4g, max %.4g", d.points, d.mean, d.rms,
                d.max);
    if (points.has_normals())
      std::printf("; normals: mean angle %.2f degrees, oriented consistency %.4f", d.mean_normal_angle,
                  d.oriented_normal_consistency);
    std::printf("\n");
    if (args.has("--json")) {
      char json[512];
      std::snprintf(json, sizeof json,
                    "{\n  \"points\": %zu,\n  \"mean\": %.17g,\n  \"rms\": %.17g,\n  \"max\": %.17g,\n"
                    "  \"mean_normal_angle\": %.17g,\n  \"oriented_normal_consistency\": %.17g\n}\n",
                    d.points, d.mean, d.rms, d.max, d.mean_normal_angle, d.oriented_normal_consistency);
      write_file_atomically(args.get("--json"), json);
    }
    return 0;
  }
  const Triangle_mesh reconstruction = read_mesh(args.positional(0, "RECONSTRUCTION"));
  const Triangle_mesh reference = read_mesh(args.positional(1, "REFERENCE"));
  if (args.positionals().size() > 2) throw Error("give two meshes: RECONSTRUCTION REFERENCE (see --help)");

  const Mesh_topology topology = analyze_topology(reconstruction);
  const std::size_t intersections = count_self_intersections(reconstruction);
  std::printf("reconstruction: %zu vertices, %zu triangles; %s; %zu self-intersecting triangle pairs\n",
              topology.vertices, topology.triangles, topology.summary().c_str(), intersections);
  const Surface_metrics metrics = compare_meshes(reconstruction, reference, options);
  print_metrics(metrics, "metrics");
  Surface_metrics floor;
  if (!args.has("--no-floor")) {
    floor = sampling_floor(reference, options);
    print_metrics(floor, "floor");
  }
  if (args.has("--json")) {
    std::string json = "{\n  \"reconstruction\": " + topology.to_json() +
                       ",\n  \"self_intersections\": " + std::to_string(intersections) +
                       ",\n  \"metrics\": " + metrics.to_json(2);
    if (!args.has("--no-floor")) json += ",\n  \"floor\": " + floor.to_json(2);
    write_file_atomically(args.get("--json"), json + "\n}\n");
  }
  return 0;
}

}  // namespace mlsurf::cli
