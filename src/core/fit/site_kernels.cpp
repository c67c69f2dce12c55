// The hot loops over the sites, a vector of sites at a time (eight doubles
// with AVX-512, four otherwise): the selection of those in support, their
// weights, and the weighted moments that make the normal equations of the
// polynomial fits.
//
// This file is compiled once per instruction set (src/CMakeLists.txt), each
// time into its own namespace MLSURF_SITE_KERNELS_ISA, and
// site_kernel_dispatch.cpp picks the widest the CPU runs. So that no code of
// a wider instruction set can stand in for another file's, everything here
// has internal linkage but the table, and nothing here allocates: the
// dispatch sizes the buffers, and the build keeps template instances out
// (-fno-implicit-templates). It includes no CGAL header and is built without
// CGAL's -frounding-math, under which GCC treats a square root as a call
// that may touch memory and vectorises no loop that takes one.
#include <mlsurf/internal/candidate_sites.h>
#include <mlsurf/internal/site_kernel_table.h>
#include <mlsurf/internal/support_sites.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#if defined(__AVX512F__) || defined(__AVX2__)
#include <immintrin.h>
#endif

#ifndef MLSURF_SITE_KERNELS_ISA
#error "build this file through src/CMakeLists.txt, which names its instruction set"
#endif
#define MLSURF_STRING_OF(x) #x
#define MLSURF_STRING(x) MLSURF_STRING_OF(x)

namespace mlsurf::internal::MLSURF_SITE_KERNELS_ISA {

namespace {

#if defined(__AVX512F__)
constexpr int width = 8;
#else
constexpr int width = 4;
#endif
static_assert(site_block % width == 0, "the arrays are padded to whole vectors");
// GCC/Clang vector extension: `width` doubles.
typedef double Lanes __attribute__((vector_size(width * sizeof(double))));

Lanes broadcast(double x) {
  Lanes v;
  for (int k = 0; k < width; ++k) v[k] = x;
  return v;
}

Lanes load(const double* a, std::size_t q) {
  Lanes v;
  std::memcpy(&v, a + q, sizeof v);
  return v;
}
Lanes load(const std::vector<double>& a, std::size_t q) { return load(a.data(), q); }

// The lanes of v summed pairwise, in a fixed order.
double lane_sum(Lanes v) {
  for (int half = width / 2; half >= 1; half /= 2)
    for (int k = 0; k < half; ++k) v[k] += v[k + half];
  return v[0];
}

// out[k] = Σ over the sites of the k-th of the K lanes `terms` computes from
// a block's (x, y, z, w, d). K accumulators per pass, so they stay in
// registers: one pass over all 45 sums spilled them to the stack and
// reloaded each on every block.
template <int K, class Terms>
void sum_terms(const Support_sites& s, const Terms& terms, double* out) {
  Lanes acc[K];
  for (Lanes& a : acc) a = broadcast(0);
  const std::size_t n = s.padded();
  for (std::size_t q = 0; q < n; q += width) {
    const Lanes x = load(s.u[0], q), y = load(s.u[1], q), z = load(s.u[2], q), w = load(s.w, q), d = load(s.d, q);
    Lanes t[K];
    terms(x, y, z, w, d, t);
    for (int k = 0; k < K; ++k) acc[k] += t[k];
  }
  for (int k = 0; k < K; ++k) out[k] = lane_sum(acc[k]);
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

// Which lanes of a are below b (a bit per lane), and storing the lanes of a
// mask packed to the front of a block (the lanes after them are garbage,
// overwritten by the next block's store).
#if defined(__AVX512F__)
unsigned lanes_below(Lanes a, Lanes b) { return _mm512_cmp_pd_mask(__m512d(a), __m512d(b), _CMP_LT_OQ); }
struct Selected_lanes {
  explicit Selected_lanes(unsigned m) : mask(__mmask8(m)) {}
  void store(Lanes v, double* out) const { _mm512_storeu_pd(out, _mm512_maskz_compress_pd(mask, __m512d(v))); }
  __mmask8 mask;
};
#elif defined(__AVX2__)
unsigned lanes_below(Lanes a, Lanes b) {
  return unsigned(_mm256_movemask_pd(_mm256_cmp_pd(__m256d(a), __m256d(b), _CMP_LT_OQ)));
}
// For each 4-bit mask, the permutation of a block's eight 32-bit halves that
// moves the doubles whose bit is set to the front, in order (AVX2 has no
// compress).
// Built at compile time: this file's code runs only where the CPU has AVX2,
// and a static initialiser would run everywhere.
struct Compaction_table {
  alignas(32) std::int32_t index[16][8] = {};
  constexpr Compaction_table() {
    for (int mask = 0; mask < 16; ++mask) {
      int out = 0;
      for (int lane = 0; lane < 4; ++lane)
        if (mask >> lane & 1) index[mask][2 * out] = 2 * lane, index[mask][2 * out + 1] = 2 * lane + 1, ++out;
      for (; out < 4; ++out) index[mask][2 * out] = 0, index[mask][2 * out + 1] = 1;
    }
  }
};
constexpr Compaction_table compaction;
struct Selected_lanes {
  explicit Selected_lanes(unsigned m)
      : permutation(_mm256_load_si256(reinterpret_cast<const __m256i*>(compaction.index[m]))) {}
  void store(Lanes v, double* out) const {
    _mm256_storeu_pd(out, _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(__m256d(v)), permutation)));
  }
  __m256i permutation;
};
#else
unsigned lanes_below(Lanes a, Lanes b) {
  unsigned mask = 0;
  for (int k = 0; k < width; ++k) mask |= unsigned(a[k] < b[k]) << k;
  return mask;
}
#endif

void select_in_support(const Candidate_sites& cs, const double* x, double inv_s, bool normals, bool reciprocal,
                       Support_sites& nb, double* h_out) {
  const std::vector<double>& radius = reciprocal ? cs.inv_h : cs.h;
  const std::size_t n = cs.padded();
  nb.normals = normals;
  std::size_t count = 0;
#if defined(__AVX512F__) || defined(__AVX2__)
  // A vector of candidates at a time: their distances, then those in
  // support packed to the front of each output at `count`.
  const Lanes px = broadcast(x[0]), py = broadcast(x[1]), pz = broadcast(x[2]), scale = broadcast(inv_s);
  Lanes index;
  for (int k = 0; k < width; ++k) index[k] = k;
  for (std::size_t q = 0; q < n; q += width, index += width) {
    const Lanes dx = load(cs.x, q) - px, dy = load(cs.y, q) - py, dz = load(cs.z, q) - pz;
    const Lanes r2 = dx * dx + dy * dy + dz * dz;
    const unsigned mask = lanes_below(r2, load(cs.support2, q));
    if (mask == 0) continue;
    const Selected_lanes selected(mask);
    selected.store(dx * scale, nb.u[0].data() + count);
    selected.store(dy * scale, nb.u[1].data() + count);
    selected.store(dz * scale, nb.u[2].data() + count);
    selected.store(r2, nb.r2.data() + count);
    selected.store(index, nb.candidate.data() + count);
    selected.store(load(radius, q), h_out + count);
    if (normals) {
      const Lanes nx = load(cs.nx, q), ny = load(cs.ny, q), nz = load(cs.nz, q);
      selected.store(-(dx * nx + dy * ny + dz * nz), nb.d.data() + count);  // S_k(x) = (x − p_k)·n_k
      selected.store(nx, nb.dd[0].data() + count);
      selected.store(ny, nb.dd[1].data() + count);
      selected.store(nz, nb.dd[2].data() + count);
    } else {
      selected.store(load(cs.d, q), nb.d.data() + count);
    }
    count += std::size_t(__builtin_popcount(mask));
  }
#else
  // One at a time, every candidate written at `count` and kept by counting
  // it: whether a candidate is in is a coin toss near the support's edge,
  // and a mispredicted branch cost more than the distance itself.
  for (std::size_t q = 0; q < n; ++q) {
    const double dx = cs.x[q] - x[0], dy = cs.y[q] - x[1], dz = cs.z[q] - x[2];
    const double r2 = dx * dx + dy * dy + dz * dz;
    nb.u[0][count] = dx * inv_s, nb.u[1][count] = dy * inv_s, nb.u[2][count] = dz * inv_s;
    nb.r2[count] = r2;
    nb.candidate[count] = double(q);
    h_out[count] = radius[q];
    if (normals) {
      nb.d[count] = -(dx * cs.nx[q] + dy * cs.ny[q] + dz * cs.nz[q]);
      nb.dd[0][count] = cs.nx[q], nb.dd[1][count] = cs.ny[q], nb.dd[2][count] = cs.nz[q];
    } else {
      nb.d[count] = cs.d[q];
    }
    count += r2 < cs.support2[q];
  }
#endif
  nb.count = count;
}

void select_candidates(const Candidate_sites& from, const double* centre, double reach2, Candidate_sites& to) {
  std::vector<double>* fields[] = {&to.x, &to.y, &to.z, &to.support2, &to.d, &to.h, &to.inv_h, &to.nx, &to.ny, &to.nz};
  const std::vector<double>* sources[] = {&from.x, &from.y, &from.z, &from.support2, &from.d,
                                          &from.h, &from.inv_h, &from.nx, &from.ny, &from.nz};
  constexpr int field_count = 10;
  std::size_t count = 0;
#if defined(__AVX512F__) || defined(__AVX2__)
  const Lanes cx = broadcast(centre[0]), cy = broadcast(centre[1]), cz = broadcast(centre[2]), reach = broadcast(reach2);
  for (std::size_t q = 0; q < from.count; q += width) {
    const Lanes dx = load(from.x, q) - cx, dy = load(from.y, q) - cy, dz = load(from.z, q) - cz;
    unsigned mask = lanes_below(dx * dx + dy * dy + dz * dz, reach);
    if (from.count - q < std::size_t(width)) mask &= (1u << (from.count - q)) - 1;  // not the padding
    if (mask == 0) continue;
    const Selected_lanes selected(mask);
    for (int f = 0; f < field_count; ++f) selected.store(load(*sources[f], q), fields[f]->data() + count);
    count += std::size_t(__builtin_popcount(mask));
  }
#else
  for (std::size_t q = 0; q < from.count; ++q) {
    const double dx = from.x[q] - centre[0], dy = from.y[q] - centre[1], dz = from.z[q] - centre[2];
    for (int f = 0; f < field_count; ++f) (*fields[f])[count] = (*sources[f])[q];
    count += dx * dx + dy * dy + dz * dz < reach2;
  }
#endif
  to.count = count;
}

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

void wendland_weights(const double* __restrict r2, const double* __restrict inv_h, std::size_t n, double* __restrict w,
                      double* __restrict g) {
  // wendland_weight() (mlsurf/weights.h) with the radius's reciprocal:
  // multiplications instead of its two divisions.
  for (std::size_t q = 0; q < n; ++q) {
    const double t = std::sqrt(r2[q]) * inv_h[q], s = 1.0 - t, s3 = s * s * s;
    w[q] = s3 * s * (4.0 * t + 1.0);
    g[q] = -20.0 * s3 * (inv_h[q] * inv_h[q]);
  }
}

double weight_sum(const Support_sites& s) {
  double sum;
  sum_terms<1>(s, [](Lanes, Lanes, Lanes, Lanes w, Lanes, Lanes* t) { t[0] = w; }, &sum);
  return sum;
}

// nearest_sites() for k = 1 (the hole cap asks at nearly every node): a
// running minimum per lane, strict so a lane keeps its earlier site, then
// the lanes' minimum, the lower position among equals. The insertion loop
// spent most of its time on lanes it then rejected.
std::size_t nearest_site(const Support_sites& s, bool zero_only, std::size_t* at, double* r2, double below) {
  const Lanes inf = broadcast(HUGE_VAL), count = broadcast(double(s.count)), step = broadcast(width);
  Lanes best = inf, best_at = broadcast(0), position;
  for (int k = 0; k < width; ++k) position[k] = k;
  for (std::size_t q = 0; q < s.count; q += width, position += step) {
    Lanes key = load(s.r2, q);
    if (zero_only) key = load(s.d, q) == 0 ? key : inf;
    key = position < count ? key : inf;  // not the padding
    const auto nearer = key < best;
    best = nearer ? key : best;
    best_at = nearer ? position : best_at;
  }
  int lane = -1;
  for (int k = 0; k < width; ++k) {
    if (!(best[k] < HUGE_VAL)) continue;
    if (lane < 0 || best[k] < best[lane] || (best[k] == best[lane] && best_at[k] < best_at[lane])) lane = k;
  }
  if (lane < 0 || !(best[lane] < below)) return 0;
  *at = std::size_t(best_at[lane]), *r2 = best[lane];
  return 1;
}

std::size_t nearest_sites(const Support_sites& s, bool zero_only, std::size_t k, std::size_t* at, double* r2,
                          double below) {
  if (k == 0) return 0;
  if (k == 1) return nearest_site(s, zero_only, at, r2, below);
  std::size_t found = 0;
  const Lanes inf = broadcast(HUGE_VAL);
  for (std::size_t q = 0; q < s.count; q += width) {
    Lanes key = load(s.r2, q);
    if (zero_only) key = load(s.d, q) == 0 ? key : inf;
    unsigned mask = lanes_below(key, broadcast(found == k ? r2[k - 1] : below));
    if (s.count - q < std::size_t(width)) mask &= (1u << (s.count - q)) - 1;  // not the padding
    if (mask == 0) continue;
    double keys[width];
    std::memcpy(keys, &key, sizeof keys);
    for (; mask; mask &= mask - 1) {
      const int lane = __builtin_ctz(mask);
      const double d2 = keys[lane];
      if (found == k && !(d2 < r2[k - 1])) continue;  // the list moved on within this block
      std::size_t j = found < k ? found++ : k - 1;
      for (; j > 0 && d2 < r2[j - 1]; --j) r2[j] = r2[j - 1], at[j] = at[j - 1];
      r2[j] = d2, at[j] = q + std::size_t(lane);
    }
  }
  return found;
}

}  // namespace

extern const Site_kernel_table table = {MLSURF_STRING(MLSURF_SITE_KERNELS_ISA), select_in_support, select_candidates,
                                        accumulate_moments, wendland_weights,  nearest_sites, weight_sum};

}  // namespace mlsurf::internal::MLSURF_SITE_KERNELS_ISA
