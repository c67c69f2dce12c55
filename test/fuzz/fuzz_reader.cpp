// A libFuzzer target for one of mlsurf's readers, chosen at compile time by
// MLSURF_FUZZ_EXTENSION ("off", "obj", "ply" or "xyz"). Each input is parsed
// as read_points() and read_mesh() would parse a file of that format. An
// Error is the expected answer to a bad file; anything else (a crash, a
// sanitizer report, another exception, a hang) is a finding. So is an error
// message with a byte outside printable text: the terminal must never get a
// file's raw bytes.
#include <mlsurf/error.h>
#include <mlsurf/point_cloud.h>

#include "io/raw_geometry.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

namespace {

const std::string path = std::string("input.") + MLSURF_FUZZ_EXTENSION;

void require_printable(const mlsurf::Error& error) {
  for (const char c : std::string_view(error.what()))
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      std::fprintf(stderr, "an error message holds a control byte: %s\n", error.what());
      std::abort();
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    mlsurf::Point_cloud cloud = mlsurf::internal::parse_points(path, text);
    mlsurf::merge_duplicate_points(cloud);
  } catch (const mlsurf::Error& error) {
    require_printable(error);
  }
  try {
    mlsurf::internal::parse_mesh(path, text);
  } catch (const mlsurf::Error& error) {
    require_printable(error);
  }
  return 0;
}
