// A small command-line parser: --name value, --flag, and positionals, with
// errors that say which option was wrong and point at --help.
#pragma once
#include <mlsurf/error.h>

#include <map>
#include <set>
#include <string>
#include <vector>

namespace mlsurf::cli {

class Arguments {
 public:
  /// \param value_options options that take a value; \param flags the others.
  Arguments(const std::string& command, int argc, char** argv, const std::set<std::string>& value_options,
            const std::set<std::string>& flags);

  bool help() const { return help_; }
  bool has(const std::string& name) const { return values_.count(name) || flags_.count(name); }
  std::string get(const std::string& name, const std::string& fallback = "") const;
  int get_int(const std::string& name, int fallback) const;
  double get_double(const std::string& name, double fallback) const;
  const std::vector<std::string>& positionals() const { return positionals_; }
  /// The one required positional argument, or an Error naming it.
  const std::string& positional(std::size_t index, const char* what) const;

 private:
  std::string command_;
  bool help_ = false;
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_;
  std::vector<std::string> positionals_;
};

}  // namespace mlsurf::cli
