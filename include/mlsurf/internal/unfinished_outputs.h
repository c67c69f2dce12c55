// The temporary files of the writes in progress, where a signal handler can
// find and remove them.
#pragma once
#include <string>

namespace mlsurf::internal {

/// \brief Registers `path` as an unfinished output for the lifetime of the
/// object, so remove_unfinished_outputs() deletes it. Register before the
/// file is created: removing a file not yet there is harmless, and no
/// moment is left when the file exists unregistered.
class Unfinished_output {
 public:
  explicit Unfinished_output(const std::string& path);
  ~Unfinished_output();
  Unfinished_output(const Unfinished_output&) = delete;
  Unfinished_output& operator=(const Unfinished_output&) = delete;

 private:
  int slot_;  // −1 when every slot was taken: the file is then not covered
};

}  // namespace mlsurf::internal
