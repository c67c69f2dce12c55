// The local weighted least-squares fit of an Mls_implicit_function_3 and its
// gradient: the polynomial fits of degree 0 to 2 with the far field's prior,
// and the point-based fits (RIMLS, APSS).
#include "mls_state.h"

#include <mlsurf/internal/small_ldlt.h>

#include <Eigen/Dense>

#include <cmath>

namespace mlsurf {

namespace {

using internal::Candidate_sites;
using internal::Support_sites;

template <int N>
Eigen::Matrix<double, N, 1> basis(const double* u) {
  Eigen::Matrix<double, N, 1> b;
  b(0) = 1.0;
  if constexpr (N >= 4) {
    b(1) = u[0], b(2) = u[1], b(3) = u[2];
  }
  if constexpr (N == 10) {
    b(4) = u[0] * u[0], b(5) = u[1] * u[1], b(6) = u[2] * u[2];
    b(7) = u[0] * u[1], b(8) = u[0] * u[2], b(9) = u[1] * u[2];
  }
  return b;
}

// The far-field prior: Tikhonov regularisation of the fit's coefficients
// towards the far field's own linear polynomial at x, π = (F, s∇F, 0…),
// with weight λ. Where the data is thin it damps the slope and curvature a
// few distant sites would otherwise extrapolate from, not just the value.
struct Prior {
  double weight = 0;
  double value = 0;
  Vector gradient = CGAL::NULL_VECTOR;         // ∇F
  Vector weight_gradient = CGAL::NULL_VECTOR;  // ∇λ
};

// The sites' moments and right-hand side (internal::accumulate_moments) at
// the fitted degree; a fit of lower degree reads its own among them.
struct Moments {
  double moments[internal::moment_slots];
  double rhs[10];
};

// Solves the weighted fit with N basis terms; false when it is ill-posed.
template <int N>
bool fit(const Support_sites& nb, const Moments& sums, const Prior& prior, double s, double& value,
         Vector* gradient) {
  if (nb.count < std::size_t(N) && N > 1) return false;
  using Matrix = Eigen::Matrix<double, N, N>;
  using Coefficients = Eigen::Matrix<double, N, 1>;
  // Σ w b bᵀ holds the moments of the products of two basis terms.
  constexpr int exponents[10][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {2, 0, 0},
                                    {0, 2, 0}, {0, 0, 2}, {1, 1, 0}, {1, 0, 1}, {0, 1, 1}};
  const double* moments = sums.moments;
  const double* rhs = sums.rhs;
  Matrix M;
  Coefficients r;
  for (int i = 0; i < N; ++i) {
    r(i) = rhs[i];
    for (int j = i; j < N; ++j) {
      const int* a = exponents[i];
      const int* b = exponents[j];
      M(i, j) = M(j, i) = moments[internal::monomial_index(a[0] + b[0], a[1] + b[1], a[2] + b[2])];
    }
  }
  Coefficients target = Coefficients::Zero();
  if (prior.weight > 0) {
    target(0) = prior.value;
    if constexpr (N >= 4)
      for (int k = 0; k < 3; ++k) target(1 + k) = s * prior.gradient[k];
    M.diagonal().array() += prior.weight;
    r += prior.weight * target;
  }
  // Conditioning estimated from the pivots, min D / max D: Eigen's rcond()
  // runs extra solves that cost a tenth of the whole evaluation.
  internal::Small_ldlt<N> ldlt;
  if (!ldlt.factor(M, 1e-10)) return false;
  const Coefficients c = ldlt.solve(r);
  if (!std::isfinite(c(0))) return false;
  value = c(0);
  if (!gradient) return true;
  // f(x) = P_x(x), so ∇f = ∇P_x(x) + Q(x), where Q is the fit's own change:
  // M ∂c = Σ b_j (∂w_j e_j + w_j ∂d_j), e_j = d_j − P_x(c_j).
  Eigen::Matrix<double, N, 3> R = Eigen::Matrix<double, N, 3>::Zero();
  for (std::size_t q = 0; q < nb.count; ++q) {
    const double u[3] = {nb.u[0][q], nb.u[1][q], nb.u[2][q]};
    const Coefficients b = basis<N>(u);
    const double e = nb.d[q] - b.dot(c);
    for (int k = 0; k < 3; ++k)
      R.col(k) += (nb.g[q] * (-u[k] * s) * e + (nb.normals ? nb.w[q] * nb.dd[k][q] : 0.0)) * b;
  }
  if (prior.weight > 0) {
    // ∂/∂x of λ(π − c): ∇λ (π − c) + λ ∂π, with ∂π ≈ (∇F, 0…).
    const Coefficients residual = target - c;
    for (int k = 0; k < 3; ++k) {
      R.col(k) += prior.weight_gradient[k] * residual;
      R(0, k) += prior.weight * prior.gradient[k];
    }
  }
  const Eigen::Matrix<double, N, 3> X = ldlt.solve(R);
  double g[3];
  for (int k = 0; k < 3; ++k) g[k] = X(0, k) + (N >= 4 ? c(1 + k) / s : 0.0);
  *gradient = Vector(g[0], g[1], g[2]);
  return true;
}

}  // namespace

// The sites within `radius` of `centre` as candidates.
void Mls_implicit_function_3::State::candidates_within(const Point& centre, double radius, Candidate_sites& out) const {
  cluster_candidates(centre, radius, nullptr, out);
}

// Fills `nb` with the candidates within the support of x.
void Mls_implicit_function_3::State::gather(const Point& x, const Candidate_sites& candidates, Support_sites& nb) const {
  thread_local std::vector<double> radius;
  radius.resize(candidates.padded() + internal::site_block);
  const double at[3] = {x.x(), x.y(), x.z()};
  const bool wendland = options.weight.kind == Weight_function::Kind::wendland;
  internal::select_in_support(candidates, at, 1.0 / support, point_sites(), wendland, nb, radius.data());
  // The weights in a loop of their own, vectorised for the default (a
  // vector of square roots at a time: scalar, they were a quarter of the
  // gather).
  if (wendland)
    internal::wendland_weights(nb.r2.data(), radius.data(), nb.count, nb.w.data(), nb.g.data());
  else
    for (std::size_t q = 0; q < nb.count; ++q) options.weight.evaluate(nb.r2[q], radius[q], nb.w[q], nb.g[q]);
  nb.pad();
}

// The weighted fit at x (or the far field where it is ill-posed).
double Mls_implicit_function_3::State::fitted(const Point& x, const Candidate_sites& candidates, Support_sites& nb, Vector* gradient) const {
  gather(x, candidates, nb);
  if (nb.count == 0) return far_field(x, gradient);
  using Method = Mls_options::Method;
  const bool polynomial = options.method == Method::constraint || options.method == Method::normal ||
                          options.method == Method::imls;
  // The polynomial fits' sums once, at the fitted degree: the total weight
  // W is their first (the same bits as weight_sum()), and a fallback to a
  // lower degree reads its own sums among them.
  Moments sums;
  if (polynomial) internal::accumulate_moments(nb, options.fitted_degree(), sums.moments, sums.rhs);
  const double total = polynomial ? sums.moments[0] : internal::weight_sum(nb);
  // The prior's weight fades from λ₀ at W = 0 to nothing at W = τ·W_ref,
  // so well-supported points get the plain fit (and skip the far field).
  Prior prior;
  const double fade = 1 - total / (prior_fade * typical_weight);
  if (prior_weight > 0 && fade > 0) {
    prior.weight = prior_weight * fade * fade;
    prior.value = far_field(x, candidates, nb, &prior.gradient);
    if (gradient) {
      // ∇λ = −2 λ₀ fade ∇W / (τ W_ref), ∇W = Σ g_j (x − c_j)
      Vector grad_total = CGAL::NULL_VECTOR;
      for (std::size_t q = 0; q < nb.count; ++q)
        grad_total = grad_total - (nb.g[q] * support) * Vector(nb.u[0][q], nb.u[1][q], nb.u[2][q]);
      prior.weight_gradient = (-2 * prior_weight * fade / (prior_fade * typical_weight)) * grad_total;
    }
  }
  if (!polynomial) {
    double value = 0, g[3] = {0, 0, 0};
    if (rbf) {
      value = rbf->value(x, gradient);
    } else if (mpu) {
      if (!mpu->evaluate(x, value, gradient)) return far_field(x, gradient);
    } else if (options.method == Method::csrbf) {
      if (!(total > 0)) return far_field(x, gradient);  // all weights vanished numerically
      value = csrbf_value(candidates, nb, total, gradient);
    } else if (options.method == Method::apss) {
      if (!internal::apss(nb, support, value)) return far_field(x, gradient);
      if (gradient) *gradient = apss_gradient(x, candidates);
    } else {
      value = internal::rimls(nb, support, options.rimls_sigma_r * h, options.rimls_sigma_n,
                              options.rimls_iterations, 1e-3 * h, gradient ? g : nullptr);
      if (gradient) *gradient = Vector(g[0], g[1], g[2]);
    }
    // The same fade to the far field as the polynomial fits, as a blend.
    if (prior.weight > 0) {
      value = (total * value + prior.weight * prior.value) / (total + prior.weight);
      if (gradient) *gradient = (total * *gradient + prior.weight * prior.gradient) / (total + prior.weight);
    }
    return value;
  }
  double value = 0;
  switch (options.fitted_degree()) {
    case 2: if (fit<10>(nb, sums, prior, support, value, gradient)) return value; [[fallthrough]];
    case 1: if (fit<4>(nb, sums, prior, support, value, gradient)) return value; [[fallthrough]];
    default: if (fit<1>(nb, sums, prior, support, value, gradient)) return value;
  }
  return far_field(x, gradient);  // all weights vanished numerically
}

// APSS has no closed-form gradient here: central differences, step 1e-6·h,
// over the same candidate sites.
Vector Mls_implicit_function_3::State::apss_gradient(const Point& x, const Candidate_sites& candidates) const {
  thread_local Support_sites local;
  const double e = 1e-6 * h;
  double g[3];
  for (int k = 0; k < 3; ++k) {
    const Vector step(k == 0 ? e : 0, k == 1 ? e : 0, k == 2 ? e : 0);
    double plus = 0, minus = 0;
    gather(x + step, candidates, local);
    const bool ok_plus = internal::apss(local, support, plus);
    gather(x - step, candidates, local);
    const bool ok_minus = internal::apss(local, support, minus);
    g[k] = ok_plus && ok_minus ? (plus - minus) / (2 * e) : 0;
  }
  return Vector(g[0], g[1], g[2]);
}

}  // namespace mlsurf
