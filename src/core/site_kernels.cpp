// The hot loops over the sites in support, four sites per vector lane
// block: the weights, and the weighted moments that make the normal
// equations of the polynomial fits. This file includes no CGAL header and is
// built without CGAL's -frounding-math, under which GCC treats a square root
// as a call that may touch memory and vectorises no loop that takes one.
#include "support_sites.h"

#include <mlsurf/weights.h>

#include <cstring>

namespace mlsurf::internal {

namespace {

typedef double Lanes __attribute__((vector_size(32)));  // GCC/Clang vector extension: 4 doubles

Lanes load(const std::vector<double>& a, std::size_t q) {
  Lanes v;
  std::memcpy(&v, a.data() + q, sizeof v);
  return v;
}

// out[k] = Σ over the sites of the k-th of the K lanes `terms` computes from
// a block's (x, y, z, w, d). K accumulators per pass, so they stay in
// registers: one pass over all 45 sums spilled them to the stack and
// reloaded each on every block.
template <int K, class Terms>
void sum_terms(const Support_sites& s, const Terms& terms, double* out) {
  Lanes acc[K];
  for (Lanes& a : acc) a = Lanes{0, 0, 0, 0};
  const std::size_t n = s.padded();
  for (std::size_t q = 0; q < n; q += 4) {
    const Lanes x = load(s.u[0], q), y = load(s.u[1], q), z = load(s.u[2], q), w = load(s.w, q), d = load(s.d, q);
    Lanes t[K];
    terms(x, y, z, w, d, t);
    for (int k = 0; k < K; ++k) acc[k] += t[k];
  }
  for (int k = 0; k < K; ++k) out[k] = (acc[k][0] + acc[k][1]) + (acc[k][2] + acc[k][3]);
}

// Exponents (a, b, c) of the terms each pass sums, in its order.
constexpr int basis_terms[10][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {2, 0, 0},
                                    {0, 2, 0}, {0, 0, 2}, {1, 1, 0}, {1, 0, 1}, {0, 1, 1}};
constexpr int cubic_terms[10][3] = {{3, 0, 0}, {0, 3, 0}, {0, 0, 3}, {2, 1, 0}, {2, 0, 1},
                                    {1, 2, 0}, {0, 2, 1}, {1, 0, 2}, {0, 1, 2}, {1, 1, 1}};
constexpr int quartic_terms[15][3] = {{4, 0, 0}, {0, 4, 0}, {0, 0, 4}, {3, 1, 0}, {3, 0, 1},
                                      {1, 3, 0}, {0, 3, 1}, {1, 0, 3}, {0, 1, 3}, {2, 2, 0},
                                      {2, 0, 2}, {0, 2, 2}, {2, 1, 1}, {1, 2, 1}, {1, 1, 2}};

template <int K>
void store(const int (*terms)[3], const double* sums, double* moments) {
  for (int k = 0; k < K; ++k) moments[monomial_index(terms[k][0], terms[k][1], terms[k][2])] = sums[k];
}

}  // namespace

void accumulate_moments(const Support_sites& s, int degree, double* moments, double* rhs) {
  if (degree == 0) {
    double sums[2];
    sum_terms<2>(s, [](Lanes, Lanes, Lanes, Lanes w, Lanes d, Lanes* t) { t[0] = w, t[1] = w * d; }, sums);
    moments[monomial_index(0, 0, 0)] = sums[0];
    rhs[0] = sums[1];
    return;
  }
  double sums[10];
  // Degree ≤ 2: the basis itself, weighted.
  sum_terms<10>(s, [](Lanes x, Lanes y, Lanes z, Lanes w, Lanes, Lanes* t) {
    const Lanes wx = w * x, wy = w * y;
    t[0] = w, t[1] = wx, t[2] = wy, t[3] = w * z;
    t[4] = wx * x, t[5] = wy * y, t[6] = w * z * z, t[7] = wx * y, t[8] = wx * z, t[9] = wy * z;
  }, sums);
  store<10>(basis_terms, sums, moments);
  if (degree == 1) {
    sum_terms<4>(s, [](Lanes x, Lanes y, Lanes z, Lanes w, Lanes d, Lanes* t) {
      const Lanes wd = w * d;
      t[0] = wd, t[1] = wd * x, t[2] = wd * y, t[3] = wd * z;
    }, rhs);
    return;
  }
  sum_terms<10>(s, [](Lanes x, Lanes y, Lanes z, Lanes w, Lanes d, Lanes* t) {
    const Lanes wd = w * d, wdx = wd * x, wdy = wd * y;
    t[0] = wd, t[1] = wdx, t[2] = wdy, t[3] = wd * z;
    t[4] = wdx * x, t[5] = wdy * y, t[6] = wd * z * z, t[7] = wdx * y, t[8] = wdx * z, t[9] = wdy * z;
  }, rhs);
  sum_terms<10>(s, [](Lanes x, Lanes y, Lanes z, Lanes w, Lanes, Lanes* t) {
    const Lanes wxx = w * x * x, wyy = w * y * y, wzz = w * z * z;
    t[0] = wxx * x, t[1] = wyy * y, t[2] = wzz * z, t[3] = wxx * y, t[4] = wxx * z;
    t[5] = wyy * x, t[6] = wyy * z, t[7] = wzz * x, t[8] = wzz * y, t[9] = w * x * y * z;
  }, sums);
  store<10>(cubic_terms, sums, moments);
  double quartic[15];
  sum_terms<8>(s, [](Lanes x, Lanes y, Lanes z, Lanes w, Lanes, Lanes* t) {
    const Lanes xx = x * x, yy = y * y, zz = z * z, wxx = w * xx, wyy = w * yy, wzz = w * zz;
    t[0] = wxx * xx, t[1] = wyy * yy, t[2] = wzz * zz, t[3] = wxx * x * y;
    t[4] = wxx * x * z, t[5] = wyy * x * y, t[6] = wyy * y * z, t[7] = wzz * x * z;
  }, quartic);
  sum_terms<7>(s, [](Lanes x, Lanes y, Lanes z, Lanes w, Lanes, Lanes* t) {
    const Lanes wxx = w * x * x, wyy = w * y * y, wzz = w * z * z;
    t[0] = wzz * y * z, t[1] = wxx * y * y, t[2] = wxx * z * z, t[3] = wyy * z * z;
    t[4] = wxx * y * z, t[5] = wyy * x * z, t[6] = wzz * x * y;
  }, quartic + 8);
  store<15>(quartic_terms, quartic, moments);
}

void wendland_weights(const double* __restrict r2, const double* __restrict h, std::size_t n, double* __restrict w,
                      double* __restrict g) {
  for (std::size_t q = 0; q < n; ++q) wendland_weight(r2[q], h[q], w[q], g[q]);
}

double weight_sum(const Support_sites& s) {
  double sum;
  sum_terms<1>(s, [](Lanes, Lanes, Lanes, Lanes w, Lanes, Lanes* t) { t[0] = w; }, &sum);
  return sum;
}

}  // namespace mlsurf::internal
