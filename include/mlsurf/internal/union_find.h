// mlsurf: disjoint sets over 0..n-1, with path halving.
#pragma once
#include <cstdint>
#include <numeric>
#include <vector>

namespace mlsurf::internal {

struct Union_find {
  std::vector<std::uint32_t> parent;
  explicit Union_find(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void join(std::uint32_t a, std::uint32_t b) { parent[find(a)] = find(b); }
};

}  // namespace mlsurf::internal
