// The reconstruction options shared by `reconstruct` and `compare`.
#include <mlsurf/error.h>

#include <cmath>
#include <string>

#include "arguments.h"
#include "commands.h"

namespace mlsurf::cli {

std::set<std::string> reconstruction_value_options() {
  return {"--degree", "--sigma-r", "--sigma-n", "--iterations", "--weight", "--power", "--radius", "--epsilon",
          "--far-field-weight", "--hole-margin", "--resolution", "--cell-size", "--lipschitz", "--align", "--min-component",
          "--threads", "--memory-limit", "--k", "--orient", "--viewpoint", "--normal-method"};
}

std::set<std::string> reconstruction_flags() { return {"--estimate-normals", "--dense", "--adaptive-radius", "--no-hole-cap", "--no-pocket-fill", "--project",
          "--exact-normals", "--keep-outliers"}; }

// "512M", "2G", "1.5G", "800000K" or plain bytes.
std::size_t parse_bytes(const std::string& text) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  const std::string unit = text.substr(used);
  double scale = 0;
  if (unit.empty() || unit == "B") scale = 1;
  else if (unit == "K" || unit == "KiB") scale = 1024.0;
  else if (unit == "M" || unit == "MiB") scale = 1048576.0;
  else if (unit == "G" || unit == "GiB") scale = 1073741824.0;
  if (used == 0 || scale == 0 || !(value > 0) || !std::isfinite(value))
    throw Error("bad --memory-limit '" + text + "'; give a size such as 512M or 2G");
  if (value * scale < 1)  // would round to 0, which means no limit
    throw Error("bad --memory-limit '" + text + "': less than one byte; give a size such as 512M or 2G");
  if (value * scale > 1e18) throw Error("bad --memory-limit '" + text + "': more than any machine has");
  return std::size_t(value * scale);
}

Reconstruction_options parse_reconstruction_options(const Arguments& args) {
  Reconstruction_options o;
  if (args.has("--method") && args.get("--method") != "poisson")
    o.mls.method = Mls_options::parse_method(args.get("--method"));
  o.mls.degree = args.get_int("--degree", o.mls.degree);
  o.mls.rimls_sigma_r = args.get_double("--sigma-r", o.mls.rimls_sigma_r);
  o.mls.rimls_sigma_n = args.get_double("--sigma-n", o.mls.rimls_sigma_n);
  o.mls.rimls_iterations = args.get_int("--iterations", o.mls.rimls_iterations);
  if (args.has("--weight")) o.mls.weight.kind = Weight_function::parse(args.get("--weight"));
  o.mls.weight.power = args.get_double("--power", o.mls.weight.power);
  o.mls.adaptive_radius = args.has("--adaptive-radius");
  if (args.has("--radius")) {  // a value asked for is used as given
    o.mls.radius = Relative_length::parse(args.get("--radius"));
    o.mls.noise_radius = 0;
  }
  o.mls.far_field_weight = args.get_double("--far-field-weight", o.mls.far_field_weight);
  o.mls.cap_holes = !args.has("--no-hole-cap");
  o.mls.fill_pockets = !args.has("--no-pocket-fill");
  if (args.has("--hole-margin")) o.mls.hole_margin = Relative_length::parse(args.get("--hole-margin"));
  if (args.has("--epsilon")) {  // a value asked for is used as given
    o.mls.epsilon = Relative_length::parse(args.get("--epsilon"));
    o.mls.max_epsilon_radius = 0;
  }
  if (args.has("--resolution")) o.grid.resolution = Grid_options::parse_resolution(args.get("--resolution"));
  o.grid.cell_size = args.get_double("--cell-size", 0);
  if (args.has("--cell-size") && !(o.grid.cell_size > 0)) throw Error("--cell-size must be positive");
  if (args.has("--align")) o.grid.alignment = Grid_options::parse_alignment(args.get("--align"));
  o.dense = args.has("--dense");
  o.lipschitz = args.get_double("--lipschitz", o.lipschitz);
  o.min_component = args.get_double("--min-component", o.min_component);
  o.project = args.has("--project");
  o.remove_outliers = !args.has("--keep-outliers");
  o.exact_normals = args.has("--exact-normals");
  o.threads = args.get_int("--threads", 0);
  if (args.has("--memory-limit")) o.memory_limit = parse_bytes(args.get("--memory-limit"));
  o.validate();
  return o;
}

}  // namespace mlsurf::cli
