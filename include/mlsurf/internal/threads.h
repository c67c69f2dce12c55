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

// For its lifetime, the calling thread's parallel regions without a
// num_threads clause (the function's construction: spacing, constraints,
// the winding tree) run on team_size(threads) threads, so a `threads`
// option limits every stage, not only those that take it; the caller's own
// setting comes back afterwards.
class Scoped_team_size {
 public:
  explicit Scoped_team_size(int threads) {
#ifdef _OPENMP
    saved_ = omp_get_max_threads();
    omp_set_num_threads(team_size(threads));
#else
    (void)threads;
#endif
  }
  ~Scoped_team_size() {
#ifdef _OPENMP
    omp_set_num_threads(saved_);
#endif
  }
  Scoped_team_size(const Scoped_team_size&) = delete;
  Scoped_team_size& operator=(const Scoped_team_size&) = delete;

 private:
  int saved_ = 1;
};

}  // namespace mlsurf
