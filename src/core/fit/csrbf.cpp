// The compactly supported RBF: each point's tangent plane plus a constant,
// under its own weight, the constants solved so that f vanishes at every
// point (Ohtake, Belyaev and Seidel 2003, with planes as the local bases).
#include "mls_state.h"

#include <mlsurf/error.h>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>

#include <cmath>

namespace mlsurf {

using internal::Candidate_sites;
using internal::Support_sites;

// f(x) = Σᵢ wᵢ(x) (gᵢ(x) + λᵢ), gᵢ(x) = (x − pᵢ)·nᵢ: row j of the system
// f(pⱼ) = 0 is Σᵢ wᵢ(pⱼ) λᵢ = −Σᵢ wᵢ(pⱼ) gᵢ(pⱼ). The rows come from the
// same gather the evaluation uses, so f at a point is what the solve made
// it. μ = Mls_options::csrbf_regularisation on the diagonal (w(0) = 1)
// bounds the condition where two points nearly coincide. With one radius for every site the matrix is symmetric and, for the
// Wendland weight, positive definite: conjugate gradients, preconditioned
// by an incomplete Cholesky factor (on luigi.off 35 iterations against 374
// with the diagonal; hound.off, whose shells overlap, converged only with
// it). With adaptive radii it is not symmetric (BiCGSTAB).
void Mls_implicit_function_3::State::solve_csrbf() {
  const std::size_t n = sites.size();
  std::vector<std::vector<std::pair<int, double>>> rows(n);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  const std::ptrdiff_t count = std::ptrdiff_t(n);
#pragma omp parallel
  {
    std::vector<std::size_t> indices;
    Candidate_sites candidates;
    Support_sites nb;
#pragma omp for schedule(dynamic, 256)
    for (std::ptrdiff_t j = 0; j < count; ++j) {
      const Point& p = sites_index().point(std::size_t(j));
      sites_index().within_radius(p, support * (1 + 1e-9), indices);
      candidates.assign(sites, sites_index(), normals, indices);
      gather(p, candidates, nb);
      double b = 0;
      auto& row = rows[std::size_t(j)];
      row.reserve(nb.count);
      for (std::size_t q = 0; q < nb.count; ++q) {
        row.emplace_back(int(indices[std::size_t(nb.candidate[q])]), nb.w[q]);
        b -= nb.w[q] * nb.d[q];
      }
      rhs[Eigen::Index(j)] = b;
    }
  }
  std::size_t entries = 0;
  for (const auto& row : rows) entries += row.size();
  Eigen::SparseMatrix<double, Eigen::RowMajor, int> A(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  {
    std::vector<Eigen::Triplet<double, int>> triplets;
    triplets.reserve(entries);
    for (std::size_t j = 0; j < n; ++j) {
      for (const auto& [i, w] : rows[j]) triplets.emplace_back(int(j), i, w);
      triplets.emplace_back(int(j), int(j), options.csrbf_regularisation);
      std::vector<std::pair<int, double>>().swap(rows[j]);
    }
    A.setFromTriplets(triplets.begin(), triplets.end());
  }
  // One solve to a relative residual of 1e-7; the hint says what to change
  // where it stops short.
  Eigen::VectorXd lambda;
  const auto solve = [&](auto& solver, const auto& matrix, const char* hint) {
    solver.setTolerance(1e-7);
    solver.setMaxIterations(2000);
    solver.compute(matrix);
    lambda = solver.solve(rhs);
    csrbf_iterations = int(solver.iterations());
    csrbf_residual = solver.error();
    if (solver.info() != Eigen::Success && !(solver.error() < 1e-5))
      throw Error("the compactly supported RBF's system did not converge (relative residual " +
                  std::to_string(solver.error()) + "): " + hint);
  };
  if (!options.adaptive_radius) {
    using Lower = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
    Eigen::ConjugateGradient<Lower, Eigen::Lower, Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::NaturalOrdering<int>>> cg;
    solve(cg, Lower(A.triangularView<Eigen::Lower>()), "a smaller --radius makes it better conditioned");
  } else {
    Eigen::BiCGSTAB<decltype(A)> bicg;
    solve(bicg, A, "try without --adaptive-radius");
  }
  if (!lambda.allFinite()) throw Error("the compactly supported RBF's solve is not finite");
  for (std::size_t i = 0; i < n; ++i) sites.d[i] = lambda[Eigen::Index(i)];
}

// f and ∇f from the sites in support, normalised by their total weight W
// (the caller's: the same zero set, and f then reads as a distance near the
// surface, as the other fits do): f = Σ w (g + λ) / W,
// ∇f = (Σ [∇w (g + λ) + w n] − f ∇W) / W, ∇w = g_w (x − c) = −s g_w u.
double Mls_implicit_function_3::State::csrbf_value(const Candidate_sites& candidates, const Support_sites& nb,
                                                   double total, Vector* gradient) const {
  double sum = 0, g[3] = {0, 0, 0}, gw[3] = {0, 0, 0};
  for (std::size_t q = 0; q < nb.count; ++q) {
    const double a = nb.d[q] + candidates.d[std::size_t(nb.candidate[q])];  // g + λ
    sum += nb.w[q] * a;
    if (gradient)
      for (int k = 0; k < 3; ++k) {
        const double dw = -support * nb.g[q] * nb.u[k][q];
        g[k] += dw * a + nb.w[q] * nb.dd[k][q];
        gw[k] += dw;
      }
  }
  const double value = sum / total;
  if (gradient) *gradient = Vector((g[0] - value * gw[0]) / total, (g[1] - value * gw[1]) / total, (g[2] - value * gw[2]) / total);
  return value;
}

}  // namespace mlsurf
