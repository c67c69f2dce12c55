// mlsurf: the process's peak resident memory, for reports and comparisons.
#pragma once
#include <cstddef>

namespace mlsurf {

/// \brief Peak resident set size of this process in bytes (Linux VmHWM), or 0
/// where the kernel does not tell. It is a process-wide high-water mark: it
/// includes whatever the caller had allocated before, so it answers "how much
/// memory did the process need", the figure `/usr/bin/time -v` prints.
std::size_t peak_memory_bytes();

/// \brief Resident set size of this process now in bytes (Linux VmRSS), or 0
/// where the kernel does not tell.
std::size_t resident_memory_bytes();

/// \brief Restarts the high-water mark at the current resident size (Linux
/// `/proc/self/clear_refs`), so the next peak_memory_bytes() covers only what
/// follows; `mlsurf compare` calls it between methods. Returns false where
/// that is not possible, in which case the peak keeps accumulating.
bool reset_peak_memory();

/// \brief Hands the heap's free pages back to the system (glibc's
/// malloc_trim). A stage's scratch of many small allocations is freed into
/// the heap, where it stays resident until reused; the pipeline calls this
/// between stages, so the next stage's peak does not count it (the 1M-point
/// sample at 512: 16 MiB off the grid stage's).
void release_free_memory();

}  // namespace mlsurf
