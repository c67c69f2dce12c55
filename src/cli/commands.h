// The mlsurf subcommands; each returns the process exit code.
#pragma once
#include <mlsurf/normals.h>
#include <mlsurf/reconstruct.h>
#include <mlsurf/shapes.h>
#include <mlsurf/types.h>

#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace mlsurf::cli {

int info_command(int argc, char** argv);
int reconstruct_command(int argc, char** argv);
int normals_command(int argc, char** argv);
int sample_command(int argc, char** argv);
int scan_command(int argc, char** argv);
int metrics_command(int argc, char** argv);
int compare_command(int argc, char** argv);
int view_command(int argc, char** argv);  ///< in mlsurf-view, not in mlsurf

/// \brief Refuses, before any work, an output (label, path) that is a
/// folder or whose folder is missing or takes no files, and one that is the
/// same file as an input or as an earlier output: by device and inode where
/// both exist (links and other spellings of a name too), by canonical path
/// where one does not yet.
/// \throws Error naming both.
void require_distinct_files(const std::vector<std::pair<std::string, std::string>>& inputs,
                            const std::vector<std::pair<std::string, std::string>>& outputs);

class Arguments;
/// The point cloud output of -o (or --output), checked to be given and in a
/// format write_points() knows. \throws Error saying what to give.
std::string point_cloud_output(const Arguments& args);
/// The options of `mlsurf reconstruct` that shape the MLS function, the grid
/// and the mesh (shared with `compare`), and their parser; `--method` is the
/// caller's to read.
std::set<std::string> reconstruction_value_options();
std::set<std::string> reconstruction_flags();
Reconstruction_options parse_reconstruction_options(const Arguments& args);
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
