// LDLᵀ without pivoting for the small symmetric positive definite systems of
// the polynomial fits.
#pragma once
#include <Eigen/Core>

#include <cmath>

namespace mlsurf::internal {

/// \brief M = L D Lᵀ for a fixed N × N symmetric positive definite M, L unit
/// lower triangular, in plain loops the compiler unrolls.
///
/// Why not Eigen::LDLT: its pivoted factorisation and solves run through
/// Eigen's dynamic-size kernels, about 500 ns per 10 × 10 fit and a tenth of
/// hound.off's evaluation; the normal matrices of the fits are positive
/// definite (a sum of w b bᵀ plus the prior's λI), for which LDLᵀ needs no
/// pivoting. A semi-definite matrix (sites too flat for a quadric) shows as
/// a pivot that is not positive or tiny against the largest (factor()
/// false), as the pivoted pivots did: in exact arithmetic every pivot lies
/// between M's smallest and largest eigenvalues, so a matrix of condition
/// below 1 / `min_pivot_ratio` always passes.
template <int N>
class Small_ldlt {
 public:
  using Matrix = Eigen::Matrix<double, N, N>;
  using Vector = Eigen::Matrix<double, N, 1>;

  /// Factors the lower triangle of M; false when a pivot is not positive or
  /// smaller than min_pivot_ratio × the largest (or not finite).
  bool factor(const Matrix& M, double min_pivot_ratio) {
    double largest = 0;
    for (int j = 0; j < N; ++j) {
      double d = M(j, j);
      for (int k = 0; k < j; ++k) d -= L_(j, k) * L_(j, k) * D_(k);
      if (!(d > 0)) return false;
      D_(j) = d;
      largest = d > largest ? d : largest;
      for (int i = j + 1; i < N; ++i) {
        double v = M(i, j);
        for (int k = 0; k < j; ++k) v -= L_(i, k) * L_(j, k) * D_(k);
        L_(i, j) = v / d;
      }
    }
    for (int j = 0; j < N; ++j)
      if (!(D_(j) > min_pivot_ratio * largest)) return false;
    return largest < HUGE_VAL;
  }

  /// x = M⁻¹ b, column by column.
  template <int Columns>
  Eigen::Matrix<double, N, Columns> solve(const Eigen::Matrix<double, N, Columns>& b) const {
    Eigen::Matrix<double, N, Columns> x = b;
    for (int c = 0; c < Columns; ++c) {
      for (int i = 1; i < N; ++i)
        for (int k = 0; k < i; ++k) x(i, c) -= L_(i, k) * x(k, c);
      for (int i = 0; i < N; ++i) x(i, c) /= D_(i);
      for (int i = N - 2; i >= 0; --i)
        for (int k = i + 1; k < N; ++k) x(i, c) -= L_(k, i) * x(k, c);
    }
    return x;
  }


 private:
  Matrix L_ = Matrix::Identity();
  Vector D_ = Vector::Zero();
};

}  // namespace mlsurf::internal
