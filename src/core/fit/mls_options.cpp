// Mls_options: validation, and the methods' names.
#include <mlsurf/error.h>
#include <mlsurf/mls_implicit_function.h>

#include <cmath>

namespace mlsurf {

int Mls_options::fitted_degree() const {
  if (method == Method::imls) return 0;
  if (degree >= 0) return degree;
  return method == Method::constraint ? 2 : 0;
}

void Mls_options::validate() const {
  if (degree < -1 || degree > 2)
    throw Error("degree must be 0, 1 or 2 (or -1 for the method's default), got " + std::to_string(degree));
  if (max_halvings < 0 || max_halvings > 60)
    throw Error("max_halvings must be in 0..60, got " + std::to_string(max_halvings));
  weight.validate();
  if (!(radius.value > 0) || !std::isfinite(radius.value)) throw Error("the radius must be positive");
  if (!(epsilon.value > 0) || !std::isfinite(epsilon.value)) throw Error("epsilon must be positive");
  if (!(max_epsilon_radius >= 0) || !std::isfinite(max_epsilon_radius))
    throw Error("max_epsilon_radius must be zero (no bound) or positive");
  if (!(rimls_sigma_r > 0) || !(rimls_sigma_n > 0) || rimls_iterations < 0 || rimls_iterations > 100)
    throw Error("RIMLS needs sigma_r > 0, sigma_n > 0 and 0..100 iterations");
  if (!(far_field_weight >= 0) || !std::isfinite(far_field_weight))
    throw Error("the far-field weight must be zero or positive");
  if (!(hole_margin.value > 0) || !std::isfinite(hole_margin.value))
    throw Error("the hole margin must be positive");
  if (!(noise_radius >= 0) || !std::isfinite(noise_radius))
    throw Error("the noise radius must be zero (off) or positive");
  if (method == Method::rbf) rbf.validate();
  if (method == Method::mpu) mpu.validate();
  if (!(csrbf_regularisation >= 0) || !std::isfinite(csrbf_regularisation))
    throw Error("the csrbf regularisation must be zero (exact interpolation) or positive");
}

bool Mls_options::sites_split_by_region() const {
  return method != Method::rbf && method != Method::csrbf && method != Method::mpu &&
         neighbour_search != Point_index::Search::brute_force;
}

Mls_options::Method Mls_options::parse_method(const std::string& name) {
  if (name == "constraint") return Method::constraint;
  if (name == "normal") return Method::normal;
  if (name == "imls") return Method::imls;
  if (name == "rimls") return Method::rimls;
  if (name == "apss") return Method::apss;
  if (name == "rbf") return Method::rbf;
  if (name == "mpu") return Method::mpu;
  if (name == "csrbf") return Method::csrbf;
  if (name == "auto") return Method::automatic;
  throw Error("unknown method '" + name + "'; use auto, constraint, normal, imls, rimls, apss, rbf, csrbf or mpu");
}

const char* Mls_options::method_name(Method method) {
  switch (method) {
    case Method::constraint: return "constraint";
    case Method::normal: return "normal";
    case Method::imls: return "imls";
    case Method::rimls: return "rimls";
    case Method::apss: return "apss";
    case Method::rbf: return "rbf";
    case Method::mpu: return "mpu";
    case Method::csrbf: return "csrbf";
    case Method::automatic: return "auto";
  }
  return "?";
}

}  // namespace mlsurf
