#include "huge_pages.h"

#include <cstdlib>
#include <unistd.h>

namespace mlsurf::cli {

void use_huge_pages(char** argv) {
#if defined(__linux__) && defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
  if (std::getenv("GLIBC_TUNABLES")) return;
  // top_pad: the main heap grows 64 MiB at a time, so its 2 MiB-aligned
  // stretches lie inside it when first touched and get huge pages; grown by
  // the default 128 KiB, hound.off's run still took 5000 4 KiB faults.
  if (setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=1:glibc.malloc.top_pad=67108864", 1) != 0) return;
  execv("/proc/self/exe", argv);
  unsetenv("GLIBC_TUNABLES");  // exec failed: carry on without
#else
  (void)argv;
#endif
}

}  // namespace mlsurf::cli
