// mlsurf-view: the viewer's own program, which `mlsurf view` starts (see
// viewer_process.h for why it is not part of mlsurf).
#include <mlsurf/error.h>
#include <mlsurf/io.h>

#include "commands.h"

#include <cstdio>
#include <new>

int main(int argc, char** argv) {
  mlsurf::remove_unfinished_outputs_on_signals();  // no half-written screenshot
  try {
    return mlsurf::cli::view_command(argc - 1, argv + 1);
  } catch (const mlsurf::Error& e) {
    std::fprintf(stderr, "mlsurf view: error: %s\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "\nmlsurf view: error: out of memory; try a lower --resolution\n");
    return 1;
  }
}
