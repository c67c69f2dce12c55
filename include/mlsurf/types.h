// mlsurf: kernel types and the plain data that flows between pipeline stages.
#pragma once
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace mlsurf {

// mlsurf's kernel, CGAL's Epick, under CGAL's own name for it, and its point
// and vector under names CGAL's namespace does not use: code that opens
// both namespaces (`using namespace CGAL; using namespace mlsurf;`) sees no
// two meanings of Point_3, Vector_3 or Kernel.
using CGAL::Epick;
using Point = Epick::Point_3;
using Vector = Epick::Vector_3;

/// \brief An input point cloud, copied once into compact arrays.
///
/// `normals` is either empty (the file had none) or has one entry per point.
/// Normals are unit length, or exactly zero where the file's normal was
/// missing, zero or not finite; `invalid_normals` counts those.
struct Point_cloud {
  std::vector<Point> points;
  std::vector<Vector> normals;
  std::size_t invalid_normals = 0;

  std::size_t size() const { return points.size(); }
  bool has_normals() const { return !normals.empty(); }
  /// True when every point carries a usable (unit) normal.
  bool has_valid_normals() const { return has_normals() && invalid_normals == 0; }
};

/// \brief An indexed triangle mesh. Triangles are counter-clockwise seen from
/// outside (right-hand rule gives the outward normal). `normals` is empty or
/// holds one unit normal per vertex.
struct Triangle_mesh {
  std::vector<Point> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<Vector> normals;
};

/// The most worker threads a `threads` option takes. More threads than
/// cores only add overhead, and OpenMP gives each one a stack: tens of
/// thousands fail to start (or crash inside libgomp).
inline constexpr int max_threads = 256;

/// An 8-bit RGB colour, used by point writers.
using Rgb = std::array<std::uint8_t, 3>;

}  // namespace mlsurf
