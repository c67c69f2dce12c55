// OpenMP team size for a `threads` option: 0 means all cores.
#pragma once
#ifdef _OPENMP
#include <omp.h>
#endif

namespace mlsurf {

inline int team_size(int threads) {
#ifdef _OPENMP
  return threads > 0 ? threads : omp_get_max_threads();
#else
  (void)threads;
  return 1;
#endif
}

}  // namespace mlsurf
