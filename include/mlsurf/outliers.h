// mlsurf: removing outliers (points far from every other) before a fit.
#pragma once
#include <mlsurf/point_index.h>
#include <mlsurf/types.h>

#include <cstddef>

namespace mlsurf {

struct Outlier_options {
  std::size_t k = 6;  ///< neighbours whose distance decides
  /// A point is an outlier where the root-mean-square distance to its k
  /// nearest neighbours exceeds this × that distance's mean over the cloud
  /// (CGAL's compute_average_spacing): far above any spacing a real sample
  /// has (a 10:1 density gradient reaches about 3.2×), far below the
  /// distance between isolated points scattered through the volume.
  double distance = 8;
  /// CGAL's removal searches every point's neighbours; first, an evenly
  /// strided subset of at most this many points is searched, and the
  /// removal runs only where one of them lies beyond `distance` (0: always).
  /// A clean cloud then costs a kd-tree and a few thousand searches (1M
  /// points: 0.6 s, doc/scans.md); outliers of a tenth of a percent or more are always
  /// seen, and rarer ones are left to the fit, which keeps their blobs
  /// apart from the surface (see Reconstruction_options::min_component).
  std::size_t screen_samples = 4000;
  void validate() const;  ///< \throws Error
};

/// \brief The screen of Outlier_options::screen_samples alone: whether an
/// evenly strided subset of `cloud` holds an outlier, so that a caller
/// copies and cleans a cloud only where that is needed.
bool may_have_outliers(const Point_cloud& cloud, const Outlier_options& options = {});
/// The same on a kd-tree already built over cloud.points (one tree can
/// serve several screens). \throws Error for an index of another size.
bool may_have_outliers(const Point_cloud& cloud, const Point_index& index, const Outlier_options& options = {});

/// \brief Removes outliers from `cloud` (points and normals alike, the rest
/// kept in order) with CGAL::remove_outliers, and returns how many.
/// \throws Error on invalid options.
std::size_t remove_outliers(Point_cloud& cloud, const Outlier_options& options = {});

}  // namespace mlsurf
