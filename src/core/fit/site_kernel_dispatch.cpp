// The site kernels' entry points (support_sites.h): they size the buffers,
// then call the kernels of the widest instruction set this CPU runs. The
// library at large is built for the baseline of its target, so that it runs
// wherever a consumer's program does; only the kernels, where vector width
// pays, come in wider versions (doc/performance.md).
#include <mlsurf/internal/candidate_sites.h>
#include <mlsurf/internal/site_kernel_table.h>
#include <mlsurf/internal/support_sites.h>

namespace mlsurf::internal {

std::vector<const Site_kernel_table*> runnable_site_kernels() {
  std::vector<const Site_kernel_table*> tables{&baseline::table};
#if defined(MLSURF_SITE_KERNELS_AVX2) || defined(MLSURF_SITE_KERNELS_AVX512)
  __builtin_cpu_init();
  const bool has_avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#endif
#ifdef MLSURF_SITE_KERNELS_AVX2
  if (has_avx2) tables.push_back(&avx2::table);
#endif
#ifdef MLSURF_SITE_KERNELS_AVX512
  if (has_avx2 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
      __builtin_cpu_supports("avx512dq"))
    tables.push_back(&avx512::table);
#endif
  return tables;
}

const Site_kernel_table& site_kernels() {
  static const Site_kernel_table& chosen = *runnable_site_kernels().back();
  return chosen;
}

void select_in_support(const Candidate_sites& candidates, const double* x, double inv_s, bool normals, bool reciprocal,
                       Support_sites& sites, double* h) {
  sites.reserve_for(candidates.padded());
  site_kernels().select_in_support(candidates, x, inv_s, normals, reciprocal, sites, h);
}

void select_candidates(const Candidate_sites& from, const double* centre, double reach2, Candidate_sites& to) {
  for (std::vector<double>* a : {&to.x, &to.y, &to.z, &to.support2, &to.d, &to.h, &to.inv_h, &to.nx, &to.ny, &to.nz})
    a->resize(from.padded() + site_block);  // a whole vector's store past the last selected
  site_kernels().select_candidates(from, centre, reach2, to);
  to.pad();
}

void accumulate_moments(const Support_sites& sites, int degree, double* moments, double* rhs) {
  site_kernels().accumulate_moments(sites, degree, moments, rhs);
}

void wendland_weights(const double* r2, const double* inv_h, std::size_t n, double* w, double* g) {
  site_kernels().wendland_weights(r2, inv_h, n, w, g);
}

std::size_t nearest_sites(const Support_sites& sites, bool zero_only, std::size_t k, std::size_t* at, double* r2,
                          double below) {
  return site_kernels().nearest_sites(sites, zero_only, k, at, r2, below);
}

double weight_sum(const Support_sites& sites) { return site_kernels().weight_sum(sites); }

}  // namespace mlsurf::internal
