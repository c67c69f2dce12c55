#include <mlsurf/band_sharing.h>
#include <mlsurf/error.h>

#include <algorithm>
#include <cstring>
#include <string>

namespace mlsurf {

void Band_sharing::validate() const {
  if (parts < 1 || part < 0 || part >= parts)
    throw Error("a band sharing needs parts >= 1 and its part in 0 .. parts - 1 (got part " + std::to_string(part) +
                " of " + std::to_string(parts) + ")");
  if (parts > 1 && !all_gather) throw Error("a band shared between processes needs their all_gather exchange");
  if (tiles < 0) throw Error("a band needs at least 1 tile, or 0 to choose (got " + std::to_string(tiles) + ")");
}

int Band_sharing::tiles_for(std::size_t points) const {
  if (tiles > 0) return tiles;
  const std::size_t share = points / std::size_t(std::max(parts, 1));
  return int(std::clamp<std::size_t>(share / points_per_tile, 1, std::size_t(most_tiles)));
}

std::vector<double> Band_sharing::gather_shares(const std::vector<double>& mine, std::size_t n) const {
  if (!shared()) {
    if (mine.size() != n) throw Error("a process's share is not every value when it runs alone");
    return mine;
  }
  const char* bytes = reinterpret_cast<const char*>(mine.data());
  const std::vector<char> all = all_gather(std::vector<char>(bytes, bytes + mine.size() * sizeof(double)));
  if (all.size() != n * sizeof(double)) throw Error("the parts' shares came back with the wrong size");
  std::vector<double> values(n);
  std::memcpy(values.data(), all.data(), all.size());
  return values;
}

}  // namespace mlsurf
