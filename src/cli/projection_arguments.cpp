#include "projection_arguments.h"

#include <mlsurf/error.h>

#include "arguments.h"

namespace mlsurf::cli {

std::set<std::string> projection_value_options() {
  return {"--method", "--radius", "--degree", "--iterations", "--tolerance", "--threads"};
}

const char* projection_options_help() {
  return R"(projection:
  --method M         levin (default): Levin's MLS projection, a reference
                     plane and a polynomial over it (needs no normals);
                     pss: Adamson and Alexa's projection onto the weighted
                     tangent plane; or the zero set of an MLS function:
                     auto, constraint, normal, imls, rimls, apss (these two
                     and the implicit ones need oriented normals)
  --radius L         support radius (default 6s; on noisy input levin and pss
                     take at least 1.3 (sigma s d)^(1/3), and levin widens
                     that up to 2x while Stein's risk estimate falls; the
                     MLS functions at least 7 x the noise sigma; s = x mean
                     spacing, d = x diagonal, a = absolute)
  --degree D         levin's polynomial degree 0..3 (default 3 on exact
                     samples, 2 on noisy ones)
  --iterations N     projection steps at most (default 20)
  --tolerance X      a step shorter than X x radius ends the projection
                     (default 1e-9)
  --threads T        worker threads (default 0: all cores)
)";
}

Projection_options parse_projection_options(const Arguments& args) {
  Projection_options o;
  o.set_method(args.get("--method", "levin"));
  if (args.has("--radius")) {
    o.radius = Relative_length::parse(args.get("--radius"));
    o.radius_given = true;
    o.function.radius = o.radius;
    o.function.noise_radius = 0;
  }
  o.degree = args.get_int("--degree", o.degree);
  if (args.has("--degree") && (o.degree < 0 || o.degree > 3)) throw Error("--degree must be 0, 1, 2 or 3");
  o.max_iterations = args.get_int("--iterations", o.max_iterations);
  o.tolerance = args.get_double("--tolerance", o.tolerance);
  o.threads = args.get_int("--threads", 0);
  if (o.threads < 0 || o.threads > 256) throw Error("--threads must be in 0..256 (0: all cores)");
  o.validate();
  return o;
}

}  // namespace mlsurf::cli
