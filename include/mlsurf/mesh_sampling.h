// mlsurf: oriented point samples drawn from a triangle mesh, with controlled defects.
#pragma once
#include <mlsurf/types.h>

#include <cstdint>

namespace mlsurf {

/// \brief What to draw from a mesh. Lengths are fractions of the mesh's
/// bounding-box diagonal, so one set of options means the same on any model.
struct Mesh_sample_options {
  std::size_t count = 100000;
  std::uint64_t seed = 1;
  double noise = 0;             ///< Gaussian position noise σ (× diagonal), along all three axes
  double outlier_fraction = 0;  ///< share of samples replaced by uniform points in the padded bbox
  /// Density falls linearly along the longest bbox axis, to (1 − nonuniform)
  /// of its peak at the far end; 0 is uniform, must be < 1.
  double nonuniform = 0;
  int holes = 0;             ///< balls around random surface points where nothing is sampled
  double hole_radius = 0.05; ///< their radius (× diagonal)
  double normal_noise = 0;   ///< Gaussian angle σ of the normals, in degrees
  double flipped_fraction = 0;  ///< share of normals turned around

  void validate() const;  ///< \throws Error on values out of range
};

/// \brief Area-uniform oriented samples of `mesh` (normals from the triangle
/// orientation), then the requested defects, all from one fixed-seed stream:
/// the same options give the same cloud on every run and machine with this
/// standard library.
/// \throws Error for a mesh with no area, or invalid options.
Point_cloud sample_mesh(const Triangle_mesh& mesh, const Mesh_sample_options& options);

}  // namespace mlsurf
