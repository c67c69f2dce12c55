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
/// takes about a fifth less time, and the top pad cuts hound.off's page
/// faults at resolution 200 from about 5000 to 600. glibc reads its tunables at
/// start-up only, hence the re-execution (a process start: about 12 ms);
/// where it fails the run goes on as it is.
void use_huge_pages(char** argv);

}  // namespace mlsurf::cli
