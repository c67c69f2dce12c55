#include <mlsurf/band_sharing.h>
#include <mlsurf/error.h>

#include <cstring>
#include <string>

namespace mlsurf {

void Band_sharing::validate() const {
  if (parts < 1 || part < 0 || part >= parts)
    throw Error("a band sharing needs parts >= 1 and its part in 0 .. parts - 1 (got part " + std::to_string(part) +
                " of " + std::to_string(parts) + ")");
  if (parts > 1 && !all_gather) throw Error("a band shared between processes needs their all_gather exchange");
}

std::vector<double> Band_sharing::gather_shares(const std::vector<double>& mine, std::size_t n) const {
  const char* bytes = reinterpret_cast<const char*>(mine.data());
  const std::vector<char> all = all_gather(std::vector<char>(bytes, bytes + mine.size() * sizeof(double)));
  if (all.size() != n * sizeof(double)) throw Error("the parts' shares came back with the wrong size");
  std::vector<double> values(n);
  std::memcpy(values.data(), all.data(), all.size());
  return values;
}

}  // namespace mlsurf
