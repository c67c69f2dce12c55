// `mlsurf compare`: several methods on one input, one report.
#include <mlsurf/error.h>
#include <mlsurf/io.h>
#include <mlsurf/metrics.h>
#include <mlsurf/internal/peak_memory.h>
#include <mlsurf/poisson.h>
#include <mlsurf/reconstruct.h>

#include "arguments.h"
#include "commands.h"
#include "run_options.h"
#include "viewer_process.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>

namespace mlsurf::cli {

static const char* compare_help = R"(usage: mlsurf compare INPUT [--reference MESH] [--methods LIST] [-o DIR] [options]

Runs each method on the same oriented points and writes, into DIR:
  METHOD.ply     each method's mesh
  report.md      one row per method: time, peak memory, V, F, closed and
                 manifold, genus, self-intersections, and with a reference
                 the metrics of 'mlsurf metrics' and the sampling floor
  report.json    the same, with each method's full reconstruction report
  METHOD.png     a picture of each mesh, all from one camera, shown in
                 report.md (drawn by mlsurf-view, the viewer, when it is
                 installed beside mlsurf and a display, or xvfb-run, is
                 there; --no-pictures skips them)
A method that fails (CGAL's Poisson crashes on small or flat clouds) gets
its error in its row; the others still run. The exit code is 0 when every
method ran, 1 when some failed (the report is written either way).

  --methods LIST     comma-separated from auto, constraint, normal, imls,
                     rimls, apss, poisson (default: auto,poisson)
  --reference MESH   the true surface, for the metrics
  -o, --output DIR   where to write (default: compare); created if missing
  --samples N        metric samples per surface (default 100000)
  --no-pictures      no METHOD.png
The MLS methods take the options of 'mlsurf reconstruct' (--resolution,
--radius, --degree, --estimate-normals, ...); Poisson uses CGAL's example
parameters.
)";

namespace {

struct Method_run {
  std::string method;
  std::string mesh_file;     ///< relative to the output folder
  std::string picture_file;  ///< relative to the output folder; empty without one
  std::string error;         ///< empty when it ran
  Reconstruction_report report;
  std::size_t self_intersections = 0;
  std::optional<Surface_metrics> metrics;
};

std::vector<std::string> parse_methods(const std::string& list) {
  std::vector<std::string> methods;
  std::stringstream s(list);
  for (std::string m; std::getline(s, m, ',');) {
    if (m != "poisson") Mls_options::parse_method(m);  // throws with the valid names
    for (const std::string& seen : methods)
      if (seen == m) throw Error("--methods lists '" + m + "' twice");
    methods.push_back(m);
  }
  if (methods.empty()) throw Error("--methods needs at least one method");
  return methods;
}

std::string fixed(double x, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, x);
  return buffer;
}

std::string general(double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.3g", x);
  return buffer;
}

// Draws the mesh file into `png` with mlsurf-view, the camera framed on the
// input; returns why it could not, or "".
std::string draw_picture(const std::string& png, const std::string& mesh_file, const Point_cloud& input) {
  CGAL::Bbox_3 box;
  for (const Point& p : input.points) box += p.bbox();
  char frame[256];
  std::snprintf(frame, sizeof frame, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", box.xmin(), box.ymin(), box.zmin(),
                box.xmax(), box.ymax(), box.zmax());
  return run_viewer({"--mesh", mesh_file, "--frame", frame, "--size", "480x360", "--screenshot", png});
}

std::string markdown(const std::string& input, std::size_t points, const std::string& reference,
                     const std::vector<Method_run>& runs, const std::optional<Surface_metrics>& floor,
                     const std::string& no_pictures) {
  std::ostringstream s;
  s << "# mlsurf compare\n\nInput: `" << input << "`, " << points << " points.";
  if (!reference.empty()) s << " Reference: `" << reference << "`.";
  s << "\n\n| method | time (s) | peak memory (MiB) | V | F | closed | manifold | genus | self-intersections |";
  int columns = 9;
  if (floor) {
    s << " accuracy | completeness | Chamfer L1 | Chamfer L2 | Hausdorff | normal consistency |";
    for (const F_score& f : floor->f_scores) s << " F@" << general(100 * f.fraction) << "% |";
    columns += 6 + int(floor->f_scores.size());
  }
  s << "\n|---|";
  for (int c = 1; c < columns; ++c) s << (c >= 5 && c <= 6 ? "---|" : "---:|");
  s << "\n";
  auto metric_cells = [&](const Surface_metrics& m) {
    s << " " << general(m.accuracy.mean) << " | " << general(m.completeness.mean) << " | " << general(m.chamfer_l1)
      << " | " << general(m.chamfer_l2) << " | " << general(m.hausdorff) << " | " << fixed(m.normal_consistency, 4);
    for (const F_score& f : m.f_scores) s << " | " << fixed(f.f, 4);
    s << " |";
  };
  for (const Method_run& r : runs) {
    if (!r.error.empty()) {
      s << "| " << r.method << " | failed: " << r.error << " |" << std::string(std::size_t(columns - 2), '|') << "\n";
      continue;
    }
    const Mesh_topology& t = r.report.topology;
    const std::string chosen = r.report.automatic_method ? " (" + r.report.method + ")" : "";  // what auto chose
    s << "| " << r.method << chosen << " | " << fixed(r.report.total_seconds(), 2) << " | "
      << fixed(double(r.report.peak_memory_bytes) / 1048576.0, 0) << " | " << t.vertices << " | " << t.triangles
      << " | " << (t.closed() ? "yes" : "no") << " | " << (t.manifold() ? "yes" : "no") << " | "
      << (t.genus() >= 0 ? std::to_string(t.genus()) : "-") << " | " << r.self_intersections << " |";
    if (r.metrics) metric_cells(*r.metrics);
    s << "\n";
  }
  if (floor) {
    s << "| *floor* |" << std::string(8, '|');
    metric_cells(*floor);
    s << "\n\nDistances are exact point-to-triangle distances (CGAL AABB tree) from " << floor->samples
      << " area-uniform samples per surface; F-score thresholds are fractions of the reference's longest "
         "bounding-box side ("
      << general(floor->reference_size)
      << "). The floor row is the reference against a resampling of itself, measured sample to sample.\n";
  }
  s << "\nTime is the reconstruction alone (input read once before); peak memory is the process's resident "
       "high-water mark during the method.\n";
  bool any_picture = false;
  for (const Method_run& r : runs) any_picture |= !r.picture_file.empty();
  if (any_picture) {
    s << "\n## Pictures\n\nAll from one camera framing the input points.\n\n|";
    for (const Method_run& r : runs)
      if (!r.picture_file.empty()) s << " " << r.method << " |";
    s << "\n|";
    for (const Method_run& r : runs)
      if (!r.picture_file.empty()) s << "---|";
    s << "\n|";
    for (const Method_run& r : runs)
      if (!r.picture_file.empty()) s << " ![" << r.method << "](" << r.picture_file << ") |";
    s << "\n";
  } else if (!no_pictures.empty()) {
    s << "\nNo pictures: " << no_pictures << ".\n";
  }
  return s.str();
}

std::string json(const std::string& input, std::size_t points, const std::string& reference,
                 const std::vector<Method_run>& runs, const std::optional<Surface_metrics>& floor) {
  auto quoted = [](const std::string& text) {
    std::string q = "\"";
    for (char c : text) {
      if (c == '"' || c == '\\') q += '\\';
      q += (c == '\n' ? ' ' : c);
    }
    return q + "\"";
  };
  std::ostringstream s;
  s << "{\n  \"input\": " << quoted(input) << ",\n  \"points\": " << points;
  if (!reference.empty()) s << ",\n  \"reference\": " << quoted(reference);
  if (floor) s << ",\n  \"floor\": " << floor->to_json(2);
  s << ",\n  \"methods\": [";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const Method_run& r = runs[i];
    s << (i ? "," : "") << "\n    {\"method\": " << quoted(r.method) << ", \"ok\": " << (r.error.empty() ? "true" : "false");
    if (!r.error.empty()) {
      s << ", \"error\": " << quoted(r.error) << "}";
      continue;
    }
    std::string report = r.report.to_json();
    while (!report.empty() && report.back() == '\n') report.pop_back();
    s << ", \"mesh\": " << quoted(r.mesh_file) << ", \"picture\": " << quoted(r.picture_file) << ", \"self_intersections\": " << r.self_intersections
      << ",\n     \"report\": " << report;
    if (r.metrics) s << ",\n     \"metrics\": " << r.metrics->to_json(5);
    s << "}";
  }
  s << "\n  ]\n}\n";
  return s.str();
}

}  // namespace

int compare_command(int argc, char** argv) {
  std::set<std::string> values = run_value_options(), flags = run_flags();
  values.erase("--method");  // --methods names them
  values.insert({"--methods", "--reference", "-o", "--output", "--samples"});
  flags.insert("--no-pictures");
  Arguments args("compare", argc, argv, values, flags);
  if (args.help()) {
    std::fputs(compare_help, stdout);
    return 0;
  }
  const std::vector<std::string> methods = parse_methods(args.get("--methods", "auto,poisson"));
  const Run_parameters parameters = parse_run_parameters(args);
  const Reconstruction_options base = parameters.reconstruction_for(parameters.estimate_normals);
  Metric_options metric_options;
  const int samples = args.get_int("--samples", int(metric_options.samples));
  if (samples < 100) throw Error("--samples must be at least 100");
  metric_options.samples = std::size_t(samples);
  metric_options.threads = base.threads;
  const std::filesystem::path folder = args.has("-o") ? args.get("-o") : args.get("--output", "compare");
  const std::string input_name = args.positional(0, "INPUT");
  if (args.positionals().size() > 1) throw Error("give one INPUT (see --help)");
  const std::string reference_name = args.get("--reference");
  std::optional<Triangle_mesh> reference;
  if (!reference_name.empty()) {  // before the long work: fail early
    reference = read_mesh(reference_name);
    if (reference->triangles.empty())
      throw Error(reference_name + " has no triangles; --reference needs a surface mesh (.off, .obj, .ply)");
  }
  Input input = load_input(input_name);
  if (parameters.estimate_normals) estimate_normals(input.cloud, parameters.normals);
  std::optional<Surface_metrics> floor;
  if (reference) floor = sampling_floor(*reference, metric_options);
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) throw Error("cannot create the output folder " + folder.string() + ": " + error.message());
  std::vector<Method_run> runs;
  // Why there are no pictures ("" while they work): asked not to, or the first failure.
  std::string no_pictures = args.has("--no-pictures") ? "--no-pictures" : "";
  for (const std::string& method : methods) {
    Method_run run;
    run.method = method;
    std::printf("%-10s ", method.c_str());
    std::fflush(stdout);
    reset_peak_memory();
    try {
      Reconstruction result;
      if (method == "poisson") {
        result = reconstruct_poisson(input.cloud);
      } else {
        Reconstruction_options options = base;
        options.mls.method = Mls_options::parse_method(method);
        result = reconstruct_surface(input.cloud, options);
      }
      run.report = result.report;
      run.mesh_file = method + ".ply";
      write_mesh((folder / run.mesh_file).string(), result.mesh);
      run.self_intersections = count_self_intersections(result.mesh);
      if (reference) run.metrics = compare_meshes(result.mesh, *reference, metric_options);
      if (no_pictures.empty()) {
        no_pictures = draw_picture((folder / (method + ".png")).string(), (folder / run.mesh_file).string(), input.cloud);
        if (no_pictures.empty()) run.picture_file = method + ".png";
      }
      std::printf("%.2f s, %zu vertices, %s", run.report.total_seconds(), run.report.topology.vertices,
                  run.report.topology.summary().c_str());
      if (run.metrics) std::printf(", F@1%% %.4f", run.metrics->f_score_at(0.01).f);
      std::printf("\n");
    } catch (const Error& e) {
      run.error = e.what();
      std::printf("failed: %s\n", e.what());
    }
    runs.push_back(std::move(run));
  }
  write_file_atomically((folder / "report.md").string(),
                        markdown(input_name, input.cloud.size(), reference_name, runs, floor, no_pictures));
  write_file_atomically((folder / "report.json").string(),
                        json(input_name, input.cloud.size(), reference_name, runs, floor));
  std::printf("report -> %s, %s\n", (folder / "report.md").c_str(), (folder / "report.json").c_str());
  for (const Method_run& r : runs)
    if (!r.error.empty()) return 1;
  return 0;
}

}  // namespace mlsurf::cli
