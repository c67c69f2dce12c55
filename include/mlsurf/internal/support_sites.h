// The sites in the support of an evaluation point, as the local fits see them.
#pragma once
#include <cmath>
#include <cstddef>
#include <vector>

namespace mlsurf::internal {

/// Sites per block of the vectorised loops (src/core/fit/site_kernels.cpp): the
/// arrays are padded to a whole number of blocks of the widest vectors used.
constexpr std::size_t site_block = 8;
constexpr std::size_t padded_count(std::size_t n) { return (n + site_block - 1) / site_block * site_block; }

/// \brief One array per field, so the hot loops load a vector of sites at a time:
/// with an array of structs, the fit spent as long transposing each block of
/// four into vector lanes as it spent summing them. The arrays hold
/// padded() entries; those past `count` have zero weight, value and slope,
/// so a vector loop needs no remainder.
struct Support_sites {
  std::size_t count = 0;     ///< sites in support
  std::vector<double> u[3];  ///< (c − x) / s, s the support radius
  std::vector<double> w, g;  ///< weight, and ∇ₓw = g (x − c)
  std::vector<double> d;     ///< right-hand side at x: a constraint value, or (x − p)·n
  std::vector<double> dd[3];  ///< ∂d/∂x: the point's normal, for point-based methods only
  bool normals = false;       ///< dd is filled (point-based methods); else ∂d/∂x = 0
  std::vector<double> r2;         ///< ‖c − x‖², unscaled
  std::vector<double> candidate;  ///< each site's index in the candidate list it came from (exact in a double)

  std::size_t padded() const { return padded_count(count); }
  /// Room for `n` sites and their padding (never shrinks, so a thread's
  /// buffers stop reallocating after its first few evaluations).
  void reserve_for(std::size_t n) {
    for (std::vector<double>* a : {&u[0], &u[1], &u[2], &w, &g, &d, &dd[0], &dd[1], &dd[2], &r2, &candidate})
      if (a->size() < padded_count(n) + site_block) a->resize(padded_count(n) + site_block);
  }
  /// Zeroes the padding after `count` entries were written.
  void pad() {
    for (std::size_t q = count; q < padded(); ++q) {
      for (std::vector<double>* a : {&u[0], &u[1], &u[2], &w, &g, &d}) (*a)[q] = 0;
      if (normals) dd[0][q] = dd[1][q] = dd[2][q] = 0;
    }
  }
};

struct Candidate_sites;

/// Fills `sites` with the candidates in their support of x (u = (c − x)·inv_s,
/// d: a constraint value, or with `normals` the plane distance (x − c)·n and
/// dd = n; r2 and candidate), and writes their radii (or with `reciprocal`
/// the radii's reciprocals) to h (room for candidates.padded() + site_block).
/// Weights and padding are the caller's. A vector of candidates at a time, those in support moved to the
/// front by a compress (AVX-512) or a permutation (AVX2), or one at a time
/// without a branch.
void select_in_support(const Candidate_sites& candidates, const double* x, double inv_s, bool normals, bool reciprocal,
                       Support_sites& sites, double* h);

/// The candidates of `from` nearer than √reach2 to `centre` into `to`, in
/// their order: a cluster's candidates split among its parts.
void select_candidates(const Candidate_sites& from, const double* centre, double reach2, Candidate_sites& to);

/// \brief The moments Σ w·m over the sites, for the monomials m = uˣᵃ uʸᵇ uᶻᶜ
/// of degree ≤ 2·`degree` (the normal matrix Σ w b bᵀ of a fit of that
/// degree holds only these: 35 distinct entries of 55 at degree 2), and the
/// right-hand side Σ w d b for the basis b of that degree. `moments` is
/// indexed by monomial_index(a, b, c); `rhs` in basis order (1; x, y, z;
/// x², y², z², xy, xz, yz). Four sites per vector lane block, a few
/// accumulators per pass so they stay in registers; lanes are summed in a
/// fixed order, so the result depends on the sites alone.
void accumulate_moments(const Support_sites& sites, int degree, double* moments, double* rhs);
constexpr int monomial_index(int a, int b, int c) { return (a * 5 + b) * 5 + c; }
constexpr int moment_slots = 125;

/// The Wendland weight and its slope factor (wendland_weight()) of `n` sites
/// at squared distances r2 with radii 1 / inv_h.
void wendland_weights(const double* r2, const double* inv_h, std::size_t n, double* w, double* g);

/// The `k` sites nearest to the evaluation point (of those with d = 0 when
/// `zero_only`, and r2 < `below`), nearest first, an earlier site ahead of an
/// equally near later one: their positions into `at` and ‖c − x‖² (the r2
/// field) into `r2`; returns how many there are (up to k). A vector of sites
/// at a time, the lanes nearer than the k-th so far (or than `below`, until
/// k are found) inserted one by one: a tight `below` skips most of them.
std::size_t nearest_sites(const Support_sites& sites, bool zero_only, std::size_t k, std::size_t* at, double* r2,
                          double below = HUGE_VAL);

/// Σ w over the sites: the same bits as accumulate_moments' moment of 1.
double weight_sum(const Support_sites& sites);

/// RIMLS (Öztireli, Guennebaud, Gross 2009) at the evaluation point from its
/// sites' plane distances d and normals dd. sigma_r is in the units of d,
/// sigma_n unitless; iterates until f moves less than `threshold` or
/// `iterations` refits. ∇f (robust weights held constant, as in the paper)
/// into *gradient when not null.
double rimls(const Support_sites& sites, double s, double sigma_r, double sigma_n, int iterations, double threshold,
             double* gradient);

/// APSS (Guennebaud and Gross 2007): the signed distance from the evaluation
/// point to the algebraic sphere fitted to the sites' positions and
/// normals; exact on samples of a sphere, stable in the plane limit. False
/// when the sites do not determine a sphere (fewer than two distinct).
bool apss(const Support_sites& sites, double s, double& distance);

}  // namespace mlsurf::internal
