// mlsurf: MLS weight functions and data-relative radii.
#pragma once
#include <cmath>
#include <string>

namespace mlsurf {

/// The Wendland weight (1 − r/h)⁴(4r/h + 1) at squared distance r2 < h², and
/// g with ∇ₓw = g·(x − c) (dw/dr · 1/r, finite at r = 0). Inline: the MLS
/// gather calls it for every site of every grid node.
inline void wendland_weight(double r2, double h, double& w, double& g) {
  const double t = std::sqrt(r2) / h, s = 1.0 - t, s3 = s * s * s;
  w = s3 * s * (4.0 * t + 1.0);
  g = -20.0 * s3 / (h * h);
}

/// \brief The radial weight of a constraint at distance r from the
/// evaluation point, with radius parameter h.
///
/// - wendland (default): w = (1 − r/h)⁴ (4r/h + 1) for r < h, else 0. C², compact.
/// - gaussian: exp(−r²/h²), cut off at r = 3h (`gaussian_cutoff`) and shifted
///   down by exp(−9) so it reaches zero continuously there.
/// - inverse_distance: r^(−p) − h^(−p) for r < h, else 0; r is clamped to at
///   least 1e-6·h so the weight stays finite on a constraint. It nearly
///   interpolates, like Shepard's method.
struct Weight_function {
  enum class Kind { wendland, gaussian, inverse_distance };
  static constexpr double gaussian_cutoff = 3.0;

  Kind kind = Kind::wendland;
  double power = 2.0;  ///< exponent p of inverse_distance, > 0

  /// Support radius as a multiple of h: w = 0 beyond it.
  double support_factor() const { return kind == Kind::gaussian ? gaussian_cutoff : 1.0; }

  /// \brief w at squared distance r2, and the factor g with ∇ₓw = g·(x − c).
  /// Requires r2 < (support_factor()·h)².
  void evaluate(double r2, double h, double& w, double& g) const;

  /// \throws Error for a non-positive inverse-distance power.
  void validate() const;
  static Kind parse(const std::string& name);  ///< \throws Error on an unknown name
  static const char* name(Kind kind);
};

/// \brief A length given relative to the data, resolved once the data's mean
/// spacing and bounding-box diagonal are known. Defaults that follow the data
/// are what make one set of parameters work on cat.off (diagonal 1432) and
/// hound.off (diagonal 1) alike.
struct Relative_length {
  enum class Unit { spacing, diagonal, absolute };
  Unit unit = Unit::spacing;
  double value = 1.0;

  double resolve(double spacing, double diagonal) const {
    return unit == Unit::spacing ? value * spacing : unit == Unit::diagonal ? value * diagonal : value;
  }
  /// Parses "4" or "4s" (× spacing), "0.05d" (× diagonal), "2.5a" (absolute).
  /// \throws Error on anything else or a non-positive value.
  static Relative_length parse(const std::string& text);
  std::string to_string() const;
};

}  // namespace mlsurf
