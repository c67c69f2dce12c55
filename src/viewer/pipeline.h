// mlsurf viewer: the reconstruction pipeline as cached stages, so a changed
// parameter recomputes only the stages after it. No OpenGL here: the stages
// are tested without a display.
#pragma once
#include <mlsurf/normals.h>
#include <mlsurf/poisson.h>
#include <mlsurf/reconstruct.h>

#include "cli/run_options.h"

#include <memory>
#include <string>
#include <vector>

namespace mlsurf::viewer {

/// Everything the viewer's panel can change: a run's parameters, whose
/// options (cli/run_options.h) say which stage each one invalidates.
using Pipeline_parameters = cli::Run_parameters;
using cli::first_changed_stage;
using cli::Stage;
using cli::stage_count;

struct Stage_timing {
  std::string name;
  double seconds = 0;
  bool cached = false;  ///< reused from an earlier run
};

/// What one run produced; immutable once published, shared with the renderer.
struct Pipeline_result {
  std::shared_ptr<const Point_cloud> cloud;  ///< the points with the normals in use
  std::shared_ptr<const Mls_implicit_function_3> function;  ///< null for Poisson
  std::shared_ptr<Grid_values> values;                      ///< null for Poisson
  std::shared_ptr<const Triangle_mesh> mesh;
  Reconstruction_report report;
  std::vector<Stage_timing> timings;
  std::string method;
  std::string error;  ///< set when the run failed; earlier stages' results remain
};

/// \brief Runs the stages that `parameters` invalidated since the last run,
/// reusing the others. Not thread-safe: one Pipeline per worker thread.
class Pipeline {
 public:
  explicit Pipeline(Point_cloud input);

  /// \brief Brings every stage up to date with `parameters`. Errors are
  /// caught into Pipeline_result::error (a bad radius must not end the
  /// viewer). Cancelled (from `progress`) propagates.
  Pipeline_result run(const Pipeline_parameters& parameters, const Progress& progress = {});

  /// How often each stage has run: tests check that only invalidated ones do.
  int runs(Stage stage) const { return runs_[int(stage)]; }

 private:
  Point_cloud input_;
  bool have_last_ = false;
  Pipeline_parameters last_;
  int valid_stages_ = 0;  // stages [0, valid_stages_) hold results for last_
  int runs_[stage_count] = {0, 0, 0, 0};
  Pipeline_result current_;
  std::shared_ptr<const Point_cloud> fitted_cloud_;  // current_.cloud without duplicates and outliers (clean_stage)
  Reconstruction_report report_;                // every stage's fields, as last computed
  bool widened_ = false;  // the cached grid is widen_radius_stage()'s blend, not the parameters' own
  bool estimated_normals_ = false;  // current_.cloud's normals are estimated: no stray normal is a view's
  std::vector<Stage_time> stage_times_[stage_count];
};

}  // namespace mlsurf::viewer
