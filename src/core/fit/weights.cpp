#include <mlsurf/error.h>
#include <mlsurf/weights.h>

#include <cmath>
#include <sstream>

namespace mlsurf {

void Weight_function::evaluate(double r2, double h, double& w, double& g) const {
  switch (kind) {
    case Kind::wendland: wendland_weight(r2, h, w, g); return;
    case Kind::gaussian: {
      static const double floor = std::exp(-gaussian_cutoff * gaussian_cutoff);
      static const double scale = 1.0 / (1.0 - floor);
      const double e = std::exp(-r2 / (h * h));
      w = (e - floor) * scale;
      g = -2.0 * e * scale / (h * h);
      return;
    }
    case Kind::inverse_distance: {
      const double r = std::max(std::sqrt(r2), 1e-6 * h);
      const double rp = std::pow(r, -power);
      w = rp - std::pow(h, -power);
      g = -power * rp / (r * r);
      return;
    }
  }
}

void Weight_function::validate() const {
  if (kind == Kind::inverse_distance && !(power > 0))
    throw Error("the inverse-distance weight needs a power > 0, got " + std::to_string(power));
}

Weight_function::Kind Weight_function::parse(const std::string& name) {
  if (name == "wendland") return Kind::wendland;
  if (name == "gaussian") return Kind::gaussian;
  if (name == "inverse" || name == "inverse_distance" || name == "inverse-distance") return Kind::inverse_distance;
  throw Error("unknown weight '" + name + "'; use wendland, gaussian or inverse");
}

const char* Weight_function::name(Kind kind) {
  switch (kind) {
    case Kind::wendland: return "wendland";
    case Kind::gaussian: return "gaussian";
    case Kind::inverse_distance: return "inverse";
  }
  return "?";
}

Relative_length Relative_length::parse(const std::string& text) {
  Relative_length length;
  std::string number = text;
  if (!text.empty() && std::isalpha(static_cast<unsigned char>(text.back()))) {
    const char unit = text.back();
    number.pop_back();
    if (unit == 's') length.unit = Unit::spacing;
    else if (unit == 'd') length.unit = Unit::diagonal;
    else if (unit == 'a') length.unit = Unit::absolute;
    else number.clear();
  }
  std::size_t used = 0;
  try {
    length.value = std::stod(number, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (number.empty() || used != number.size() || !(length.value > 0) || !std::isfinite(length.value))
    throw Error("bad length '" + text +
                "'; give a positive number with an optional unit: 4 or 4s (× mean spacing), "
                "0.05d (× bounding-box diagonal), 2.5a (absolute)");
  return length;
}

std::string Relative_length::to_string() const {
  std::ostringstream s;
  s << value << (unit == Unit::spacing ? "s" : unit == Unit::diagonal ? "d" : "a");
  return s.str();
}

}  // namespace mlsurf
