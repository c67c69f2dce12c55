#include <mlsurf/error.h>
#include <mlsurf/io.h>

#include "commands.h"

#include <cstdio>
#include <unistd.h>

namespace mlsurf::cli {

Input load_input(const std::string& spec) {
  Input input;
  input.name = spec;
  const std::string prefix = "builtin:";
  if (spec.rfind(prefix, 0) != 0) {
    input.cloud = read_points(spec);
    return input;
  }
  std::string name = spec.substr(prefix.size());
  Sample_options sampling;
  sampling.count = 20000;
  const std::size_t colon = name.find(':');
  if (colon != std::string::npos) {
    const std::string count = name.substr(colon + 1);
    name = name.substr(0, colon);
    std::size_t used = 0;
    long n = 0;
    try {
      n = std::stol(count, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != count.size() || n < 10 || n > 100000000)
      throw Error("bad point count '" + count + "' in '" + spec + "'; use builtin:NAME:COUNT with 10 ≤ COUNT");
    sampling.count = std::size_t(n);
  }
  input.shape = make_shape(name);
  input.cloud = sample_shape(*input.shape, sampling);
  return input;
}

Progress_bar::Progress_bar(bool shown) : enabled_(shown && ::isatty(2) == 1) {}

bool Progress_bar::update(const std::string& stage, double fraction) {
  if (!enabled_) return true;
  const int percent = int(fraction * 100);
  if (stage == stage_ && percent == last_) return true;
  stage_ = stage, last_ = percent;
  const int width = 30, filled = percent * width / 100;
  std::fprintf(stderr, "\r%-10s [%s%s] %3d%%", stage.c_str(), std::string(std::size_t(filled), '#').c_str(),
               std::string(std::size_t(width - filled), ' ').c_str(), percent);
  std::fflush(stderr);
  return true;
}

void Progress_bar::finish() {
  if (enabled_ && last_ >= 0) std::fprintf(stderr, "\r%60s\r", "");
}

}  // namespace mlsurf::cli
