// The site kernels of one instruction set, and the choice among them.
#pragma once
#include <cstddef>
#include <vector>

namespace mlsurf::internal {

struct Candidate_sites;
struct Support_sites;

/// \brief The functions of src/core/fit/site_kernels.cpp as compiled for one
/// instruction set. They do what the functions of the same name in
/// support_sites.h promise, on buffers already sized for them.
struct Site_kernel_table {
  const char* instruction_set;  ///< "baseline", "avx2" or "avx512"
  void (*select_in_support)(const Candidate_sites&, const double*, double, bool, bool, Support_sites&, double*);
  void (*select_candidates)(const Candidate_sites&, const double*, double, Candidate_sites&);
  void (*accumulate_moments)(const Support_sites&, int, double*, double*);
  void (*wendland_weights)(const double*, const double*, std::size_t, double*, double*);
  std::size_t (*nearest_sites)(const Support_sites&, bool, std::size_t, std::size_t*, double*, double);
  double (*weight_sum)(const Support_sites&);
};

namespace baseline {
extern const Site_kernel_table table;
}
namespace avx2 {
extern const Site_kernel_table table;
}
namespace avx512 {
extern const Site_kernel_table table;
}

/// The tables this build holds that this CPU can run, narrowest first.
std::vector<const Site_kernel_table*> runnable_site_kernels();

/// The widest of runnable_site_kernels(), chosen once.
const Site_kernel_table& site_kernels();

}  // namespace mlsurf::internal
