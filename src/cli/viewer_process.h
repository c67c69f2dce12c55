// The viewer lives in its own program, mlsurf-view, installed beside
// mlsurf: every other command then starts without the GUI libraries (GLFW,
// epoxy, X11: about 3.5 ms of each process start here, twice per run with
// the huge-page restart) and runs where they are not installed.
#pragma once
#include <string>
#include <vector>

namespace mlsurf::cli {

/// Replaces this process by mlsurf-view with `argc` arguments `argv` (the
/// ones after `mlsurf view`). \throws Error when mlsurf-view is not there.
[[noreturn]] void exec_viewer(int argc, char** argv);

/// Runs mlsurf-view with `arguments` and waits for it: "" when it succeeded,
/// otherwise why not (its error message, or that it is not installed).
std::string run_viewer(const std::vector<std::string>& arguments);

}  // namespace mlsurf::cli
