// OpenMP team size for a `threads` option: 0 means all cores.
#pragma once
#include <exception>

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

/// Runs a() and b() at once on two threads when the team size allows, else
/// one after the other. An exception from either is rethrown here once both
/// are done (an exception may not leave an OpenMP block).
template <class A, class B>
void run_both(A&& a, B&& b) {
  std::exception_ptr failure[2];
  auto run = [&failure](auto& task, int slot) {
    try {
      task();
    } catch (...) {
      failure[slot] = std::current_exception();
    }
  };
#pragma omp parallel sections num_threads(2) if (team_size(0) > 1)
  {
#pragma omp section
    run(a, 0);
#pragma omp section
    run(b, 1);
  }
  for (const std::exception_ptr& e : failure)
    if (e) std::rethrow_exception(e);
}

}  // namespace mlsurf
