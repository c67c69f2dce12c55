// Checking outputs before any work: the point cloud's path and format, that
// each output's folder exists and takes files, and that no output would
// overwrite an input or another output.
#include <mlsurf/error.h>
#include <mlsurf/io.h>

#include "arguments.h"

#include "commands.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <sys/stat.h>
#include <unistd.h>

namespace mlsurf::cli {

namespace {

struct File_identity {
  bool exists = false;
  dev_t device = 0;
  ino_t inode = 0;
  std::string canonical;  // where the file would be, for outputs not yet made
};

File_identity identify(const std::string& path) {
  File_identity id;
  struct stat info {};
  if (::stat(path.c_str(), &info) == 0) {
    id.exists = true;
    id.device = info.st_dev;
    id.inode = info.st_ino;
  }
  std::error_code error;
  id.canonical = std::filesystem::weakly_canonical(path, error).string();
  if (error) id.canonical = path;
  return id;
}

bool same_file(const File_identity& a, const File_identity& b) {
  if (a.exists && b.exists) return a.device == b.device && a.inode == b.inode;  // links and other names too
  return a.canonical == b.canonical;
}

// A bad folder is said before the computation, not after it.
void require_writable_folder(const std::string& what, const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (fs::is_directory(path, error)) throw Error(what + " " + path + " is a folder; give a file name");
  const fs::path parent = fs::path(path).parent_path();
  const fs::path folder = parent.empty() ? fs::path(".") : parent;
  if (!fs::is_directory(folder, error))
    throw Error(what + " " + path + ": the folder " + folder.string() + " does not exist; create it first");
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    throw Error(what + " " + path + ": cannot write into the folder " + folder.string() + " (" +
                std::strerror(errno) + ")");
}

}  // namespace

std::string point_cloud_output(const Arguments& args) {
  const std::string output = args.has("-o") ? args.get("-o") : args.get("--output");
  if (output.empty()) throw Error("give the output point cloud with -o FILE.ply (see --help)");
  if (!is_point_path(output)) throw Error(output + ": unknown point format; use .ply, .xyz or .off");
  return output;
}

void require_distinct_files(const std::vector<std::pair<std::string, std::string>>& inputs,
                            const std::vector<std::pair<std::string, std::string>>& outputs) {
  std::vector<File_identity> seen;
  for (const auto& [what, path] : inputs) seen.push_back(identify(path));
  for (std::size_t o = 0; o < outputs.size(); ++o) {
    require_writable_folder(outputs[o].first, outputs[o].second);
    const File_identity id = identify(outputs[o].second);
    for (std::size_t i = 0; i < inputs.size(); ++i)
      if (same_file(id, seen[i]))
        throw Error(outputs[o].first + " " + outputs[o].second + " is the " + inputs[i].first +
                    "; writing it would destroy the input: choose another name");
    for (std::size_t p = 0; p < o; ++p)
      if (same_file(id, seen[inputs.size() + p]))
        throw Error(outputs[o].first + " and " + outputs[p].first + " are the same file (" + outputs[o].second +
                    "); give each output its own name");
    seen.push_back(id);
  }
}

}  // namespace mlsurf::cli
