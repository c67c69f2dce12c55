// mlsurf: a virtual range scanner: multi-view scans of a mesh with a scanner's defects.
#pragma once
#include <mlsurf/types.h>

#include <cstdint>
#include <vector>

namespace mlsurf {

/// \brief How to scan a mesh, after Berger et al. 2013 ("A benchmark for
/// surface reconstruction"). Lengths are fractions of the mesh's
/// bounding-box diagonal, so one set of options means the same on any model.
/// The defaults look like a structured-light scanner's: noise of a few
/// hundredths of a millimetre at arm's length, returns lost beyond 75° of
/// incidence, views registered to about a tenth of a pixel's footprint.
struct Scan_options {
  /// Camera positions. Empty: `views` positions evenly spread (a Fibonacci
  /// lattice) on a sphere of radius `distance` around the box's centre.
  /// Every camera looks at the centre.
  std::vector<Point> cameras;
  int views = 8;
  double distance = 1.5;  ///< camera distance from the box's centre (× diagonal); > 0.5, outside the box
  /// Rays per side of each view's square range image; the image spans the
  /// box's bounding sphere, so its footprint on the object is about
  /// 2·distance·tan(α)/resolution with sin α = 0.5/distance.
  int resolution = 256;
  double noise = 0.0005;   ///< Gaussian noise along the ray, σ = noise × range
  double max_angle = 75;   ///< a return is lost where the ray meets the surface farther than this from its normal (degrees)
  /// Each view's points move by a rigid motion of at most this (× diagonal)
  /// within the bounding sphere: half of it a translation, half a rotation
  /// about the centre.
  double misregistration = 0.001;
  double outlier_fraction = 0;  ///< share of extra points, uniform in the padded box (× the scanned count)
  /// Normals from the mesh's triangles instead of, as a scanner gives them,
  /// a plane fitted to the range image's 5 × 5 neighbourhood of each pixel
  /// (across no depth jump) and turned towards the view's camera.
  bool exact_normals = false;
  std::uint64_t seed = 1;

  void validate() const;  ///< \throws Error on values out of range
};

/// The points of a scan, with the view each came from.
struct Scan {
  Point_cloud cloud;
  std::vector<std::int32_t> view;   ///< per point, the index into `cameras`
  std::vector<Point> cameras;     ///< the camera positions used
  std::vector<std::size_t> dropped_grazing;  ///< per view, returns lost to max_angle
};

/// \brief Casts every view's rays at `mesh` (CGAL's AABB tree; first hits,
/// so what no camera sees stays unsampled), then adds the defects. The same
/// options give the same points on every run and any number of threads.
/// \throws Error for a mesh with no triangles, invalid options, or a scan
///   that sees nothing.
Scan scan_mesh(const Triangle_mesh& mesh, const Scan_options& options);

}  // namespace mlsurf
