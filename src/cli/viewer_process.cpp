#include "viewer_process.h"

#include <mlsurf/error.h>

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace mlsurf::cli {

namespace {

const char* not_installed =
    "mlsurf-view is not installed beside mlsurf; install libglfw3-dev libimgui-dev libepoxy-dev libstb-dev "
    "(scripts/setup does) and reconfigure with -DMLSURF_BUILD_VIEWER=ON";

// mlsurf-view in the folder of this executable (the build tree's src/, or
// the installed bin/), or "".
std::string viewer_path() {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) return "";
  const std::filesystem::path viewer = self.parent_path() / "mlsurf-view";
  return ::access(viewer.c_str(), X_OK) == 0 ? viewer.string() : "";
}

std::string trimmed_message(std::string text) {
  const std::string prefix = "mlsurf view: error: ";
  const std::size_t at = text.rfind(prefix);
  if (at != std::string::npos) text = text.substr(at + prefix.size());
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  return text;
}

}  // namespace

void exec_viewer(int argc, char** argv) {
  const std::string viewer = viewer_path();
  if (viewer.empty()) throw Error(not_installed);
  std::vector<char*> arguments{const_cast<char*>("mlsurf-view")};
  arguments.insert(arguments.end(), argv, argv + argc);
  arguments.push_back(nullptr);
  ::execv(viewer.c_str(), arguments.data());
  throw Error("cannot start " + viewer + ": " + std::strerror(errno));
}

std::string run_viewer(const std::vector<std::string>& arguments) {
  const std::string viewer = viewer_path();
  if (viewer.empty()) return not_installed;
  std::vector<char*> argv{const_cast<char*>("mlsurf-view")};
  for (const std::string& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  int pipe_ends[2];
  if (::pipe(pipe_ends) != 0) return std::string("cannot start mlsurf-view: ") + std::strerror(errno);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);  // its "-> PNG" line
  posix_spawn_file_actions_adddup2(&actions, pipe_ends[1], 2);              // its error, if any
  posix_spawn_file_actions_addclose(&actions, pipe_ends[0]);
  pid_t child = 0;
  const int spawned = posix_spawn(&child, viewer.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipe_ends[1]);
  std::string errors;
  if (spawned == 0) {
    char buffer[4096];
    for (ssize_t n; (n = ::read(pipe_ends[0], buffer, sizeof buffer)) != 0;) {
      if (n > 0) errors.append(buffer, std::size_t(n));
      else if (errno != EINTR) break;
    }
  }
  ::close(pipe_ends[0]);
  if (spawned != 0) return "cannot start " + viewer + ": " + std::strerror(spawned);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return "";
  const std::string message = trimmed_message(errors);
  if (!message.empty()) return message;
  return WIFSIGNALED(status) ? "mlsurf-view died of signal " + std::to_string(WTERMSIG(status))
                             : "mlsurf-view failed with status " + std::to_string(WEXITSTATUS(status));
}

}  // namespace mlsurf::cli
