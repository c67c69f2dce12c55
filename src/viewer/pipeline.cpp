#include "pipeline.h"

#include <mlsurf/error.h>
#include <mlsurf/internal/peak_memory.h>

#include <chrono>

namespace mlsurf::viewer {

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

Pipeline::Pipeline(Point_cloud input) : input_(std::move(input)) {}

Pipeline_result Pipeline::run(const Pipeline_parameters& parameters, const Progress& progress) {
  int first = have_last_ ? std::min(valid_stages_, first_changed_stage(last_, parameters)) : 0;
  if (widened_ && first > int(Stage::sample)) first = int(Stage::sample);
  widened_ = false;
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
          Normal_estimation_options normal_options = parameters.normals;
          if (progress) normal_options.progress = [&](double fraction) { return progress("normals", fraction); };
          estimate_normals(*cloud, normal_options);
          current_.cloud = std::move(cloud);
          estimated_normals_ = true;
          report_.stages.push_back({"normals", seconds_since(start)});
        } else {
          current_.cloud = std::make_shared<const Point_cloud>(input_);
          estimated_normals_ = false;
        }
      } else if (parameters.poisson) {
        if (stage == Stage::mesh) {
          Reconstruction poisson = reconstruct_poisson(*current_.cloud);
          report_ = poisson.report;
          current_.mesh = std::make_shared<const Triangle_mesh>(std::move(poisson.mesh));
        }
      } else if (stage == Stage::fit) {
        auto cleaned = std::make_shared<Point_cloud>();
        Reconstruction_options cleaning = parameters.reconstruction_for(estimated_normals_);
        cleaning.progress = progress;
        const Point_cloud& fitted = clean_stage(*current_.cloud, cleaning, report_, *cleaned);
        fitted_cloud_ = &fitted == cleaned.get() ? std::shared_ptr<const Point_cloud>(std::move(cleaned)) : current_.cloud;
        current_.function = fit_stage(*fitted_cloud_, options, report_);
      } else if (stage == Stage::sample) {
        current_.values = sample_stage(*fitted_cloud_, *current_.function, options, report_);
      } else {
        Reconstruction run;
        run.mesh = mesh_stage(*current_.values, *current_.function, options, report_);
        run.report = std::move(report_);
        run.function = current_.function;
        run.values = current_.values;
        // A wider radius that fits fewer handles blends into the grid around
        // them, so the next change samples the function asked for again.
        if (widen_radius_stage(*fitted_cloud_, options, run)) {
          current_.values = run.values;
          widened_ = true;
        }
        report_ = std::move(run.report);
        current_.mesh = std::make_shared<const Triangle_mesh>(std::move(run.mesh));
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
