#include "huge_pages.h"

#include <cstdlib>
#include <unistd.h>

namespace mlsurf::cli {

void use_huge_pages(char** argv) {
#if defined(__linux__) && defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
  if (std::getenv("GLIBC_TUNABLES")) return;
  if (setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=1", 1) != 0) return;
  execv("/proc/self/exe", argv);
  unsetenv("GLIBC_TUNABLES");  // exec failed: carry on without
#else
  (void)argv;
#endif
}

}  // namespace mlsurf::cli
