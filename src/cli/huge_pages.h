// mlsurf CLI: transparent huge pages for malloc's large blocks.
#pragma once

namespace mlsurf::cli {

/// \brief Re-executes the program once with glibc's malloc told to back its
/// large blocks with transparent huge pages (GLIBC_TUNABLES
/// glibc.malloc.hugetlb=1, glibc 2.35 and later, and a 64 MiB top pad so
/// the main heap's growth is huge-page aligned), unless GLIBC_TUNABLES is
/// already set: then it leaves it alone, and setting it (even empty) is how
/// to opt out.
///
/// Why: on this project's VM a 4 KiB page fault costs several µs, and a 1M
/// point reconstruction touches a few GB of fresh memory (the sites, the
/// band, the mesh); with huge pages the 1M bunny sample at resolution 512
/// went from 15.6 to 12.6 s (fit 3.8 → 2.5 s, marching cubes 1.2 → 0.8 s;
/// CHANGES.md, measurement log); the top pad took hound.off at resolution 200 from
/// about 5000 faults to 600 and 0.61 to 0.53 s. glibc reads its tunables at
/// start-up only, hence the re-execution (a process start: about 12 ms);
/// where it fails the run goes on as it is.
void use_huge_pages(char** argv);

}  // namespace mlsurf::cli
