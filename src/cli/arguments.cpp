#include "arguments.h"

#include <cmath>

namespace mlsurf::cli {

Arguments::Arguments(const std::string& command, int argc, char** argv, const std::set<std::string>& value_options,
                     const std::set<std::string>& flags)
    : command_(command) {
  for (int i = 0; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      help_ = true;
      continue;
    }
    if (a.size() > 1 && a[0] == '-' && !(std::isdigit(static_cast<unsigned char>(a[1])) || a[1] == '.')) {
      std::string name = a, value;
      const std::size_t eq = a.find('=');
      const bool inline_value = eq != std::string::npos;
      if (inline_value) name = a.substr(0, eq), value = a.substr(eq + 1);
      if (flags.count(name) && !inline_value) {
        flags_.insert(name);
      } else if (value_options.count(name)) {
        if (!inline_value) {
          if (i + 1 >= argc) throw Error("option " + name + " needs a value (see --help)");
          value = argv[++i];
        }
        values_[name] = value;
      } else {
        throw Error("unknown option '" + name + "' (see mlsurf " + command_ + " --help)");
      }
    } else {
      positionals_.push_back(a);
    }
  }
}

std::string Arguments::get(const std::string& name, const std::string& fallback) const {
  auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

int Arguments::get_int(const std::string& name, int fallback) const {
  auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  std::size_t used = 0;
  int v = 0;
  try {
    v = std::stoi(it->second, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != it->second.size())
    throw Error(name + " takes a whole number, got '" + it->second + "'");
  return v;
}

double Arguments::get_double(const std::string& name, double fallback) const {
  auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(it->second, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != it->second.size() || !std::isfinite(v))
    throw Error(name + " takes a number, got '" + it->second + "'");
  return v;
}

const std::string& Arguments::positional(std::size_t index, const char* what) const {
  if (index >= positionals_.size())
    throw Error("missing " + std::string(what) + " (see mlsurf " + command_ + " --help)");
  return positionals_[index];
}

}  // namespace mlsurf::cli
