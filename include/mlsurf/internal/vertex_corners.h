// mlsurf: the corners of a triangle mesh around each of its vertices.
#pragma once
#include <mlsurf/types.h>

#include <cstdint>
#include <vector>

namespace mlsurf::internal {

/// Corner c of triangle t is 3t + c. Vertex v's corners are
/// corners[first[v] .. first[v + 1]), in increasing order: a counting sort,
/// linear in the corners.
struct Vertex_corners {
  std::vector<std::uint32_t> first;
  std::vector<std::uint32_t> corners;

  explicit Vertex_corners(const Triangle_mesh& mesh)
      : first(mesh.vertices.size() + 1, 0), corners(3 * mesh.triangles.size()) {
    for (const auto& tri : mesh.triangles)
      for (std::uint32_t v : tri) ++first[v + 1];
    for (std::size_t v = 0; v + 1 < first.size(); ++v) first[v + 1] += first[v];
    std::vector<std::uint32_t> fill(first.begin(), first.end() - 1);
    for (std::size_t c = 0; c < corners.size(); ++c) corners[fill[mesh.triangles[c / 3][c % 3]]++] = std::uint32_t(c);
  }
};

}  // namespace mlsurf::internal
