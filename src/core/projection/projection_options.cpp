#include <mlsurf/error.h>
#include <mlsurf/projection.h>

#include <cmath>

namespace mlsurf {

void Projection_options::validate() const {
  if (degree < -1 || degree > 3) throw Error("the projection's degree must be 0, 1, 2 or 3");
  if (!(radius.value > 0) || !std::isfinite(radius.value)) throw Error("the projection's radius must be positive");
  if (max_iterations < 1 || max_iterations > 1000) throw Error("the projection's iterations must be in 1..1000");
  if (!(tolerance > 0) || !(tolerance < 1)) throw Error("the projection's tolerance must lie in (0, 1)");
  if (threads < 0) throw Error("threads must be 0 (all cores) or positive");
  if (method == Method::implicit) function.validate();
}

void Projection_options::set_method(const std::string& name) {
  if (name == "levin") {
    method = Method::levin;
  } else if (name == "pss") {
    method = Method::pss;
  } else {
    try {
      function.method = Mls_options::parse_method(name);
    } catch (const Error&) {
      throw Error("unknown projection '" + name +
                  "'; use levin, pss, or the zero set of auto, constraint, normal, imls, rimls or apss");
    }
    method = Method::implicit;
  }
}

std::string Projection_options::method_name() const {
  switch (method) {
    case Method::levin: return "levin";
    case Method::pss: return "pss";
    case Method::implicit: return Mls_options::method_name(function.method);
  }
  return "?";
}

}  // namespace mlsurf
