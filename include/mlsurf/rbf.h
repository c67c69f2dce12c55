// mlsurf: a global radial basis function fitted to value constraints, with
// greedy centre selection (Carr et al. 2001).
#pragma once
#include <mlsurf/types.h>
#include <mlsurf/weights.h>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace mlsurf {

/// \brief Options of Rbf_interpolant.
struct Rbf_options {
  /// The radial function φ. Each is conditionally positive definite of an
  /// order a polynomial of degree 1 serves, so the system with that
  /// polynomial has one solution for distinct centres.
  enum class Kernel {
    biharmonic,   ///< φ(r) = r, Carr's choice: the smoothest interpolant in 3D (least bending energy)
    triharmonic,  ///< φ(r) = r³: smoother still, worse conditioned
    thin_plate    ///< φ(r) = r² log r
  };
  Kernel kernel = Kernel::biharmonic;
  /// The greedy fit stops once every constraint is fitted to within this
  /// (default 0.1 mean spacings: well below the offsets ε, so the offsets'
  /// signs hold).
  Relative_length accuracy{Relative_length::Unit::spacing, 0.1};
  /// Centres of the first fit, an even subset of the constraints.
  std::size_t initial_centres = 600;
  /// At most this many centres: the dense solve costs n³/3 operations and
  /// 2n² doubles (4000: a few seconds and 256 MiB on two cores). The fit ends there with
  /// the accuracy it reached (Rbf_interpolant::max_residual()).
  std::size_t max_centres = 4000;

  void validate() const;  ///< \throws Error
  static Kernel parse_kernel(const std::string& name);  ///< \throws Error
  static const char* kernel_name(Kernel kernel);
};

/// \brief s(x) = Σ_j λ_j φ(‖x − c_j‖) + a + b·x, fitted to values d_i at
/// positions x_i by Carr's greedy selection: a fit on a few centres, then
/// again with the constraints it fits worst added as centres, until every
/// residual |s(x_i) − d_i| is below the accuracy or the centres reach
/// max_centres. On the centres s interpolates (to solver precision).
///
/// The system [A P; Pᵀ 0][λ; c] = [d; 0] is solved in the null space of Pᵀ
/// (Pᵀλ = 0): λ = Q₂μ with Q₂ the columns of P's QR orthogonal to P, and
/// ±Q₂ᵀAQ₂ is positive definite for the kernel's sign, so Cholesky solves
/// it. Coordinates are centred and scaled by the positions' extent.
class Rbf_interpolant {
 public:
  /// `spacing` and `diagonal` resolve the accuracy. \throws Error on fewer
  /// than 5 positions, a size mismatch, or a singular fit (the positions all
  /// on a plane).
  Rbf_interpolant(const std::vector<Point>& positions, const std::vector<double>& values,
                  const Rbf_options& options, double spacing, double diagonal);
  ~Rbf_interpolant();
  Rbf_interpolant(Rbf_interpolant&&) noexcept;
  Rbf_interpolant& operator=(Rbf_interpolant&&) noexcept;

  /// s(x), and ∇s(x) into `gradient` when given. Thread-safe.
  double value(const Point& x, Vector* gradient = nullptr) const;

  std::size_t centre_count() const;
  /// The largest |s(x_i) − d_i| over every constraint after the last fit.
  double max_residual() const;
  double accuracy() const;  ///< the accuracy asked for, absolute
  int rounds() const;       ///< fits solved

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace mlsurf
