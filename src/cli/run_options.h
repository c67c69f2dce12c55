// What a run of reconstruct, compare or view can be told, and each of its
// options defined once: flag, help, the pipeline stage it changes, how the
// command line sets it and how its value reads. The parsers, the help, the
// viewer's stage cache and the JSON report all walk the one table, so none
// of them can miss a field.
#pragma once
#include <mlsurf/normals.h>
#include <mlsurf/reconstruct.h>

#include <set>
#include <string>
#include <vector>

namespace mlsurf::cli {

class Arguments;

/// Everything a run can change.
struct Run_parameters {
  /// The MLS method, or Poisson (CGAL's, through reconstruct_poisson()).
  bool poisson = false;
  Reconstruction_options reconstruction;
  /// Normals from the file, or estimated (PCA/jet with orientation); files
  /// without normals are always estimated.
  bool estimate_normals = false;
  Normal_estimation_options normals;

  /// `reconstruction` for a cloud whose normals were estimated or read.
  /// Estimated normals are fitted to the merged points, so none is a scan
  /// view's stray: the stray-normal screen runs on a file's normals only.
  Reconstruction_options reconstruction_for(bool normals_estimated) const;
  /// The label the panel and reports show: "constraint", ..., "poisson".
  std::string method_label() const;
  /// Sets the method from a label; \throws Error on an unknown one.
  void set_method(const std::string& label);
};

/// The pipeline's stages in order; a change to an option invalidates its
/// stage and every later one. `none`: the option never changes the result
/// (the thread count).
enum class Stage { normals, fit, sample, mesh, none };
constexpr int stage_count = 4;  ///< the stages before `none`

/// One option of a run.
struct Run_option {
  const char* flag;      ///< "--degree"; empty for a setting no flag reaches
  const char* argument;  ///< "D" for an option with a value; null for a flag
  const char* section;   ///< the help's heading: function, grid, input, mesh, normals
  /// The help, wrapped to the help's width: the first line follows the flag,
  /// the others are indented under it.
  const char* help;
  Stage stage;
  /// Sets the option from the command line where `args` has it.
  void (*set)(const Arguments& args, const char* flag, Run_parameters& parameters);
  /// The value as used, exactly (doubles to the last bit), or empty where it
  /// does not apply (a fit's option under Poisson, the estimator's without
  /// --estimate-normals).
  std::string (*value)(const Run_parameters& parameters);
};

/// The table, in the help's order.
const std::vector<Run_option>& run_options();

/// The flags of the table's options that take a value, and those that do not
/// (for Arguments); `--method` is the command's own.
std::set<std::string> run_value_options();
std::set<std::string> run_flags();

/// \brief The run's parameters from the command line: every option of the
/// table, and `--method` where the command takes it. \throws Error on a bad
/// value or an impossible combination.
Run_parameters parse_run_parameters(const Arguments& args);

/// The flags of the normal estimator's options (`mlsurf normals`), all with
/// a value, the estimator's named `method_flag`.
std::set<std::string> normal_value_options(const char* method_flag);

/// The normal estimator's options alone (`mlsurf normals`), its estimator
/// under `method_flag`. \throws Error as parse_run_parameters().
Normal_estimation_options parse_normal_options(const Arguments& args, const char* method_flag);

/// The help of the table's options, under their section headings.
std::string run_options_help();
/// The help of the normal estimator's options (`mlsurf normals`), the
/// estimator under `method_flag`.
std::string normal_options_help(const char* method_flag);

/// The first stage whose options differ between `a` and `b`, or stage_count
/// when nothing that matters changed.
int first_changed_stage(const Run_parameters& a, const Run_parameters& b);

/// The options as a JSON object, flag (without dashes) to value, those that
/// apply only; `indent` spaces before each member.
std::string run_options_json(const Run_parameters& parameters, int indent);

}  // namespace mlsurf::cli
