#include <mlsurf/internal/peak_memory.h>

#include <malloc.h>

#include <fstream>
#include <string>

namespace mlsurf {

std::size_t peak_memory_bytes() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::size_t(std::stoull(line.substr(6))) * 1024;  // in kB
  return 0;
}

bool reset_peak_memory() {
  ::malloc_trim(0);  // hand freed heap back first, or the new mark starts at the old peak
  std::ofstream clear("/proc/self/clear_refs");
  clear << "5";  // 5: reset the peak RSS (Linux ≥ 4.0)
  clear.flush();
  return bool(clear);
}

}  // namespace mlsurf
