// The mlsurf subcommands; each returns the process exit code.
#pragma once
#include <mlsurf/band_sharing.h>
#include <mlsurf/normals.h>
#include <mlsurf/reconstruct.h>
#include <mlsurf/shapes.h>
#include <mlsurf/types.h>

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace mlsurf::cli {

int info_command(int argc, char** argv);
/// What one process of a distributed run (mlsurf-mpi) changes in reconstruct.
struct Process_role {
  Band_sharing sharing;  ///< its part of the run
  bool writes = true;    ///< writes the outputs and prints: the one process of a run that does
  /// Called by every process once its arguments and input are read, before
  /// the first exchange.
  std::function<void()> ready;
  /// Called by every process with its report once the mesh is made.
  std::function<void(const Reconstruction_report&)> finished;
};
int reconstruct_command(int argc, char** argv, const Process_role& role = {});
/// reconstruct's --help, for mlsurf-mpi's too.
std::string reconstruct_help();
int normals_command(int argc, char** argv);
int sample_command(int argc, char** argv);
int scan_command(int argc, char** argv);
int smooth_command(int argc, char** argv);
int resample_command(int argc, char** argv);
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
  explicit Progress_bar(bool shown = true);  ///< `shown` false: never drawn
  bool update(const std::string& stage, double fraction);
  void finish();

 private:
  bool enabled_;
  std::string stage_;
  int last_ = -1;
};

}  // namespace mlsurf::cli
