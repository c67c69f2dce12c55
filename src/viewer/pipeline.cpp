#include "pipeline.h"

#include <mlsurf/error.h>
#include <mlsurf/internal/peak_memory.h>

#include <chrono>

namespace mlsurf::viewer {

std::string Pipeline_parameters::method_label() const {
  return poisson ? "poisson" : Mls_options::method_name(reconstruction.mls.method);
}

void Pipeline_parameters::set_method(const std::string& label) {
  poisson = label == "poisson";
  if (!poisson) reconstruction.mls.method = Mls_options::parse_method(label);
}

const char* stage_name(Stage stage) {
  switch (stage) {
    case Stage::normals: return "normals";
    case Stage::fit: return "fit";
    case Stage::sample: return "sample";
    case Stage::mesh: return "mesh";
  }
  return "?";
}

namespace {

bool same_length(const Relative_length& a, const Relative_length& b) {
  return a.unit == b.unit && a.value == b.value;
}

bool same_normals(const Pipeline_parameters& a, const Pipeline_parameters& b) {
  if (a.estimate_normals != b.estimate_normals) return false;
  if (!a.estimate_normals) return true;
  const Normal_estimation_options &x = a.normals, &y = b.normals;
  return x.method == y.method && x.orientation == y.orientation && x.k == y.k && x.viewpoint == y.viewpoint;
}

bool same_fit(const Pipeline_parameters& a, const Pipeline_parameters& b) {
  if (a.poisson != b.poisson) return false;
  if (a.poisson) return true;  // Poisson has no separate fit; its one run is the mesh stage
  const Mls_options &x = a.reconstruction.mls, &y = b.reconstruction.mls;
  return x.method == y.method && x.degree == y.degree && x.weight.kind == y.weight.kind &&
         x.weight.power == y.weight.power && same_length(x.radius, y.radius) &&
         x.adaptive_radius == y.adaptive_radius && same_length(x.epsilon, y.epsilon) &&
         x.max_epsilon_radius == y.max_epsilon_radius &&
         x.rimls_sigma_r == y.rimls_sigma_r && x.rimls_sigma_n == y.rimls_sigma_n &&
         x.rimls_iterations == y.rimls_iterations && x.max_halvings == y.max_halvings &&
         x.far_field_weight == y.far_field_weight && x.neighbour_search == y.neighbour_search &&
         x.cap_holes == y.cap_holes && x.fill_pockets == y.fill_pockets && same_length(x.hole_margin, y.hole_margin);
}

bool same_sample(const Pipeline_parameters& a, const Pipeline_parameters& b) {
  if (a.poisson) return true;
  const Reconstruction_options &x = a.reconstruction, &y = b.reconstruction;
  const Grid_options &g = x.grid, &h = y.grid;
  return g.alignment == h.alignment && g.resolution == h.resolution && g.cell_size == h.cell_size &&
         x.lipschitz == y.lipschitz && x.dense == y.dense && x.memory_limit == y.memory_limit;
}

bool same_mesh(const Pipeline_parameters& a, const Pipeline_parameters& b) {
  if (a.poisson) return true;
  const Reconstruction_options &x = a.reconstruction, &y = b.reconstruction;
  return x.min_component == y.min_component && x.project == y.project && x.exact_normals == y.exact_normals;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int first_changed_stage(const Pipeline_parameters& a, const Pipeline_parameters& b) {
  if (!same_normals(a, b)) return int(Stage::normals);
  if (!same_fit(a, b)) return int(Stage::fit);
  if (!same_sample(a, b)) return int(Stage::sample);
  if (!same_mesh(a, b)) return int(Stage::mesh);
  return stage_count;
}

Pipeline::Pipeline(Point_cloud input) : input_(std::move(input)) {}

Pipeline_result Pipeline::run(const Pipeline_parameters& parameters, const Progress& progress) {
  const int first = have_last_ ? std::min(valid_stages_, first_changed_stage(last_, parameters)) : 0;
  last_ = parameters;
  have_last_ = true;
  valid_stages_ = first;
  current_.error.clear();
  current_.method = parameters.method_label();
  // Outputs of the stages that rerun go first, so a failure leaves none stale.
  if (first <= int(Stage::normals)) current_.cloud = nullptr;
  if (first <= int(Stage::fit)) current_.function = nullptr;
  if (first <= int(Stage::sample)) current_.values = nullptr;
  if (first <= int(Stage::mesh)) current_.mesh = nullptr;

  Reconstruction_options options = parameters.reconstruction;
  options.progress = progress;
  try {
    for (int s = first; s < stage_count; ++s) {
      const Stage stage = Stage(s);
      // Each library stage fills its own fields of the one report, so the
      // fields of kept stages stay as they were; only its times are per stage.
      report_.stages.clear();
      if (stage == Stage::normals) {
        if (parameters.estimate_normals || !input_.has_valid_normals()) {
          const auto start = std::chrono::steady_clock::now();
          auto cloud = std::make_shared<Point_cloud>(input_);
          estimate_normals(*cloud, parameters.normals);
          current_.cloud = std::move(cloud);
          report_.stages.push_back({"normals", seconds_since(start)});
        } else {
          current_.cloud = std::make_shared<const Point_cloud>(input_);
        }
      } else if (parameters.poisson) {
        if (stage == Stage::mesh) {
          Reconstruction poisson = reconstruct_poisson(*current_.cloud);
          report_ = poisson.report;
          current_.mesh = std::make_shared<const Triangle_mesh>(std::move(poisson.mesh));
        }
      } else if (stage == Stage::fit) {
        current_.function = fit_stage(*current_.cloud, options, report_);
      } else if (stage == Stage::sample) {
        current_.values = sample_stage(*current_.cloud, *current_.function, options, report_);
      } else {
        current_.mesh =
            std::make_shared<const Triangle_mesh>(mesh_stage(*current_.values, *current_.function, options, report_));
      }
      stage_times_[s] = report_.stages;
      ++runs_[s];
      valid_stages_ = s + 1;
    }
  } catch (const Cancelled&) {
    throw;
  } catch (const std::exception& e) {
    current_.error = e.what();
  }

  // The times of every valid stage, marking the reused ones.
  Pipeline_result result = current_;
  result.report = report_;
  result.report.stages.clear();
  for (int s = 0; s < valid_stages_; ++s)
    for (const Stage_time& t : stage_times_[s]) {
      result.timings.push_back({t.name, t.seconds, s < first});
      result.report.stages.push_back(t);
    }
  result.report.peak_memory_bytes = peak_memory_bytes();
  if (!result.mesh && result.error.empty()) result.error = "no mesh";
  return result;
}

}  // namespace mlsurf::viewer
