// The mlsurf subcommands; each returns the process exit code.
#pragma once
#include <mlsurf/normals.h>
#include <mlsurf/shapes.h>
#include <mlsurf/types.h>

#include <memory>
#include <string>

namespace mlsurf::cli {

int info_command(int argc, char** argv);
int reconstruct_command(int argc, char** argv);
int normals_command(int argc, char** argv);
int sample_command(int argc, char** argv);

class Arguments;
/// The normal-estimation options shared by `normals` and `reconstruct
/// --estimate-normals`; the estimator's option is `method_option`.
Normal_estimation_options parse_normal_options(const Arguments& args, const std::string& method_option);

/// Input named on the command line: a file, or `builtin:NAME[:COUNT]` for a
/// sample of one of the analytic shapes (sphere, torus, box).
struct Input {
  Point_cloud cloud;
  std::string name;
  std::unique_ptr<Analytic_shape> shape;  ///< set for builtin inputs: the exact surface
};
Input load_input(const std::string& spec);

/// A progress bar on stderr, drawn only when stderr is a terminal.
class Progress_bar {
 public:
  Progress_bar();
  bool update(const std::string& stage, double fraction);
  void finish();

 private:
  bool enabled_;
  std::string stage_;
  int last_ = -1;
};

}  // namespace mlsurf::cli
