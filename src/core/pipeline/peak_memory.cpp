#include <mlsurf/internal/peak_memory.h>

#include <malloc.h>

#include <fstream>
#include <string>

namespace mlsurf {

namespace {

// A field of /proc/self/status, in bytes (the kernel gives kB).
std::size_t status_bytes(const char* field) {
  const std::size_t length = std::char_traits<char>::length(field);
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.compare(0, length, field) == 0) return std::size_t(std::stoull(line.substr(length))) * 1024;
  return 0;
}

}  // namespace

std::size_t peak_memory_bytes() { return status_bytes("VmHWM:"); }
std::size_t resident_memory_bytes() { return status_bytes("VmRSS:"); }

void release_free_memory() { ::malloc_trim(0); }

bool reset_peak_memory() {
  release_free_memory();  // first, or the new mark starts at the old peak
  std::ofstream clear("/proc/self/clear_refs");
  clear << "5";  // 5: reset the peak RSS (Linux ≥ 4.0)
  clear.flush();
  return bool(clear);
}

}  // namespace mlsurf
