#include <mlsurf/constraints.h>
#include <mlsurf/internal/grid_io.h>
#include <mlsurf/io.h>
#include <mlsurf/poisson.h>
#include <mlsurf/reconstruct.h>

#include "arguments.h"
#include "commands.h"
#include "run_options.h"

#include <cmath>
#include <cstdio>

namespace mlsurf::cli {

static const char* reconstruct_intro = R"(usage: mlsurf reconstruct INPUT -o OUTPUT [options]

Builds an MLS implicit function on the oriented points of INPUT, samples it on
the band of a grid around them, and writes the zero set as a closed, oriented
triangle mesh (OUTPUT: .ply (binary), .off or .obj).

INPUT is a .off, .obj, .ply or .xyz file with normals, or builtin:NAME[:COUNT]
(sphere, torus, box): then the error against the exact surface is printed.

Lengths accept a unit suffix: s = x mean spacing (default), d = x bounding-box
diagonal, a = absolute. Defaults follow the data, so no tuning is needed
between a model 1 unit across and one 1000 units across.

)";

static const char* reconstruct_output_help = R"(output:
  -o, --output FILE  the mesh (required)
  --ascii            ascii PLY instead of binary
  --save-constraints FILE  the constraint points as coloured PLY
                     (blue surface, red outside, green inside)
  --save-grid BASE   BASE.ply: evaluated nodes coloured by sign;
                     BASE.vtk: all node values as a ParaView volume
  --report FILE      the run's report as JSON
  --quiet            no summary on stdout
)";

namespace {

void print_summary(const Reconstruction_report& r, const std::string& output) {
  std::printf("input:       %zu points, mean spacing %g, diagonal %g", r.points, r.mean_spacing, r.diagonal);
  if (r.merged_duplicates) std::printf(" (%zu duplicates merged first)", r.merged_duplicates);
  if (r.removed_outliers) std::printf(" (%zu outliers removed first)", r.removed_outliers);
  if (r.replaced_normals) std::printf(" (%zu stray normals replaced first)", r.replaced_normals);
  std::printf("\n");
  if (r.grid_nodes == 0) {  // CGAL's Poisson: no MLS function, no grid
    std::printf("function:    CGAL Poisson reconstruction, meshed by CGAL's surface mesher\n");
  } else {
    if (r.noise_growth > 0) {
      if (r.noise > 0)
        std::printf("noise:       %g (%.2f spacings; the scatter grows %.2fx from 24 to 96 neighbours)\n", r.noise,
                    r.noise / r.mean_spacing, r.noise_growth);
      else
        std::printf("noise:       none found (the scatter grows %.2fx from 24 to 96 neighbours: the shape's)\n",
                    r.noise_growth);
    }
    const bool mls = r.method != "rbf" && r.method != "csrbf" && r.method != "mpu";
    std::printf("function:    %s%s%s, %zu sites", r.method.c_str(), mls ? " MLS" : "", r.automatic_method ? " (auto)" : "",
                r.constraints);
    if (r.dropped_offsets) std::printf(" (%zu points kept no offsets)", r.dropped_offsets);
    std::printf(", radius %g, support %g", r.radius, r.support);
    if (r.hole_margin > 0) std::printf(", holes capped beyond %g", r.hole_margin);
    std::printf("\n");
    if (r.radius_trials.size() > 1) {  // the handle check refitted at wider radii
      std::printf("radius:     ");
      for (std::size_t i = 0; i < r.radius_trials.size(); ++i)
        std::printf("%s %g (%.3gs) genus %d%s", i ? "," : "", r.radius_trials[i].radius,
                    r.radius_trials[i].radius / r.mean_spacing, r.radius_trials[i].genus,
                    r.radius_trials[i].blended ? " around the handles" : "");
      if (r.refit_radius > 0)
        std::printf("; kept %g in the %zu band bricks around %zu handle windows: the handles a wider support "
                    "closes were the fit's\n", r.refit_radius, r.refit_bricks, r.handle_windows);
      else if (r.radius == r.radius_trials[0].radius)
        std::printf("; kept %g: a wider support keeps the handles, so they are the shape's\n", r.radius);
      else
        std::printf("; kept %g: the handles a wider support closes were the fit's\n", r.radius);
    } else if (r.radius_trials.size() == 1) {  // handles, but none small
      std::printf("radius:      %g (%.3gs) genus %d; no handle fits in a window two widest supports across: they "
                  "are the shape's, not refitted\n", r.radius, r.radius / r.mean_spacing, r.radius_trials[0].genus);
    }
    if (r.rbf_centres)
      std::printf("rbf:         %zu centres after %d fits, largest residual %g (%s %g)\n", r.rbf_centres,
                  r.rbf_rounds, r.rbf_residual, r.rbf_residual <= r.rbf_accuracy ? "within the accuracy" : "above the accuracy",
                  r.rbf_accuracy);
    if (r.csrbf_iterations)
      std::printf("csrbf:       %d conjugate-gradient iterations, relative residual %.2g\n", r.csrbf_iterations,
                  r.csrbf_residual);
    if (r.mpu_cells)
      std::printf("mpu:         %zu cells (%zu at creases or corners) to depth %d, largest fitting error %g (tolerance %g)\n",
                  r.mpu_cells, r.mpu_sharp_cells, r.mpu_depth, r.mpu_error, r.mpu_tolerance);
    std::printf("grid:        %d x %d x %d cells, %zu band nodes of %zu (%.1f%%), %.1f MiB\n", r.grid_cells[0],
                r.grid_cells[1], r.grid_cells[2], r.band_nodes, r.grid_nodes,
                100.0 * double(r.band_nodes) / double(r.grid_nodes), double(r.grid_memory_bytes) / 1048576.0);
    std::printf("evaluated:   f at %zu nodes (%.1f%% of the band), the rest interpolated where proven\n",
                r.evaluations, 100.0 * double(r.evaluations) / double(std::max<std::size_t>(r.band_nodes, 1)));
    if (r.tiles > 1)
      std::printf("tiles:       %d filled in turn, at most %zu sites indexed at once; %.2fx the fit's %zu sites in all\n",
                  r.tiles, r.tile_sites_most, double(r.part_sites) / double(std::max<std::size_t>(r.constraints, 1)),
                  r.constraints);
    if (r.hole_front_bricks)
      std::printf("holes:       %zu bricks beyond the band evaluated, closing holes wider than it\n",
                  r.hole_front_bricks);
    if (r.far_field_pockets)
      std::printf("far field:   %zu sign pockets beyond every site's support removed\n", r.far_field_pockets);
  }
  std::printf("time:       ");
  for (const Stage_time& s : r.stages) std::printf(" %s %.3fs", s.name.c_str(), s.seconds);
  std::printf(", total %.3fs\n", r.total_seconds());
  if (!r.stages.empty() && r.stages.back().peak_bytes > 0) {
    std::printf("memory:      peak MiB after");
    for (const Stage_time& s : r.stages) std::printf(" %s %.0f", s.name.c_str(), double(s.peak_bytes) / 1048576.0);
    std::printf("\n");
  }
  std::printf("mesh:        %zu vertices, %zu triangles -> %s\n", r.topology.vertices, r.topology.triangles,
              output.c_str());
  std::printf("topology:    %s", r.topology.summary().c_str());
  if (r.removed_components) std::printf(" (%zu small components removed)", r.removed_components);
  std::printf("\n");
}

}  // namespace

std::string reconstruct_help() {
  return std::string(reconstruct_intro) + run_options_help() + reconstruct_output_help;
}

int reconstruct_command(int argc, char** argv, const Process_role& role) {
  std::set<std::string> values = run_value_options(), flags = run_flags();
  values.insert({"-o", "--output", "--save-constraints", "--save-grid", "--report"});
  flags.insert({"--ascii", "--quiet"});
  Arguments args("reconstruct", argc, argv, values, flags);
  if (args.help()) {
    if (role.writes) std::fputs(reconstruct_help().c_str(), stdout);
    return 0;
  }
  const std::string output = args.has("-o") ? args.get("-o") : args.get("--output");
  if (output.empty()) throw Error("give the output mesh with -o FILE (see --help)");
  if (!is_mesh_path(output)) throw Error(output + ": unknown mesh format; use .ply, .off or .obj");
  const Run_parameters parameters = parse_run_parameters(args);  // validated for poisson too: no silent typos
  const bool poisson = parameters.poisson;
  Reconstruction_options options = parameters.reconstruction_for(parameters.estimate_normals);
  options.keep_function = args.has("--save-constraints") || args.has("--save-grid");
  options.keep_grid = args.has("--save-grid");
  // Impossible combinations fail before any work, and before a mesh is written.
  if (poisson && (args.has("--save-constraints") || args.has("--save-grid")))
    throw Error("--save-constraints and --save-grid belong to the MLS methods, not to poisson");
  const auto no_constraints = [](const std::string& method) {
    return Error("--save-constraints needs --method constraint (" + method + " MLS has no offset constraints)");
  };
  if (args.has("--save-constraints") && options.mls.method != Mls_options::Method::constraint &&
      options.mls.method != Mls_options::Method::automatic)
    throw no_constraints(Mls_options::method_name(options.mls.method));
  if (args.has("--save-constraints") && !is_point_path(args.get("--save-constraints"), true))
    throw Error(args.get("--save-constraints") + ": the constraints are coloured points; give a .ply file");
  std::string grid_base = args.get("--save-grid");
  if (grid_base.size() > 4 && (grid_base.substr(grid_base.size() - 4) == ".ply" || grid_base.substr(grid_base.size() - 4) == ".vtk"))
    grid_base.resize(grid_base.size() - 4);
  std::vector<std::pair<std::string, std::string>> outputs{{"the output", output}};
  if (args.has("--report")) outputs.emplace_back("--report", args.get("--report"));
  if (args.has("--save-constraints")) outputs.emplace_back("--save-constraints", args.get("--save-constraints"));
  if (args.has("--save-grid")) {
    outputs.emplace_back("--save-grid's points", grid_base + ".ply");
    outputs.emplace_back("--save-grid's volume", grid_base + ".vtk");
  }
  require_distinct_files({{"input", args.positional(0, "INPUT")}}, outputs);
  if (role.sharing.shared() && poisson) throw Error("CGAL's Poisson runs in one process: run it with mlsurf reconstruct");
  if (options.band_sharing.tiles > 1 && poisson) throw Error("CGAL's Poisson solves one global system: drop --tiles");
  options.band_sharing.part = role.sharing.part;  // --tiles stays the option's
  options.band_sharing.parts = role.sharing.parts;
  options.band_sharing.all_gather = role.sharing.all_gather;
  Input input = load_input(args.positional(0, "INPUT"));
  if (role.ready) role.ready();
  const bool quiet = args.has("--quiet") || !role.writes;
  Progress_bar bar(role.writes);
  if (parameters.estimate_normals) {
    Normal_estimation_options normal_options = parameters.normals;
    normal_options.progress = [&](double fraction) { return bar.update("normals", fraction); };
    const Normal_estimation_report report = estimate_normals(input.cloud, normal_options);
    bar.finish();
    if (!quiet) {
      const std::string how = report.k ? std::string(Normal_estimation_options::method_name(report.method)) +
                                             ", k = " + std::to_string(report.k)
                                       : "winding-number consistency";
      std::printf("normals:     %zu estimated (%s, oriented by %s)\n", report.points, how.c_str(),
                  Normal_estimation_options::orientation_name(report.orientation));
    }
  }

  options.progress = [&](const std::string& stage, double fraction) { return bar.update(stage, fraction); };
  Reconstruction result = poisson ? reconstruct_poisson(input.cloud) : reconstruct_surface(input.cloud, options);
  bar.finish();
  if (args.has("--save-constraints") && !result.function->constraints())  // before anything is written
    throw no_constraints(result.report.method + ", chosen for noisy input,");
  if (role.finished) role.finished(result.report);
  if (!role.writes) return 0;

  write_mesh(output, result.mesh, args.has("--ascii"));
  if (args.has("--save-constraints")) write_constraints(args.get("--save-constraints"), *result.function->constraints());
  if (args.has("--save-grid")) {
    write_grid_points(grid_base + ".ply", *result.values, result.function->support_radius());
    const auto& f = *result.function;
    write_grid_volume(grid_base + ".vtk", *result.values, [&](const Point& x) { return f.far_field(x); });
  }
  std::string error_json;
  if (!args.has("--quiet")) print_summary(result.report, output);
  if (result.report.normal_disagreement > Reconstruction_report::inconsistent_normals)
    std::fprintf(stderr,
                 "warning: %.0f%% of neighbouring normals along the surface point apart: the normals look "
                 "inconsistently oriented, and the mesh may be inside out in places; try --estimate-normals\n",
                 100 * result.report.normal_disagreement);
  if (input.shape) {
    double sum = 0, worst = 0;
    for (const Point& v : result.mesh.vertices) {
      const double d = std::abs(input.shape->signed_distance(v));
      sum += d, worst = std::max(worst, d);
    }
    const double mean = result.mesh.vertices.empty() ? 0 : sum / double(result.mesh.vertices.size());
    if (!args.has("--quiet"))
      std::printf("error:       mean %.3g, max %.3g vertex distance to the exact %s (%.2f%% / %.2f%% of the diagonal)\n",
                  mean, worst, input.shape->name().c_str(), 100 * mean / result.report.diagonal,
                  100 * worst / result.report.diagonal);
    char buffer[160];
    std::snprintf(buffer, sizeof buffer, ",\n  \"exact_error\": {\"mean\": %.10g, \"max\": %.10g}", mean, worst);
    error_json = buffer;
  }
  if (args.has("--report")) {
    std::string json = result.report.to_json();
    const std::size_t close = json.rfind("\n}");
    json.insert(close, error_json + ",\n  \"options\": " + run_options_json(parameters, 4));
    write_file_atomically(args.get("--report"), json);
  }
  return 0;
}

}  // namespace mlsurf::cli
