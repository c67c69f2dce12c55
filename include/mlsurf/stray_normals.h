// mlsurf: replacing the given normals that fit neither their neighbourhood's
// plane nor a face of their own (a scan's per-view normals where its views
// disagree).
#pragma once
#include <mlsurf/point_index.h>
#include <mlsurf/types.h>

#include <cstddef>

namespace mlsurf {

/// \brief When a given normal strays, and how the cloud is screened first.
///
/// A scanner estimates each normal from its own view's range image. Where
/// misregistered views overlap at a thin part or an edge, a view's normals
/// can follow a face the merged points do not show: on a 10-view scan of
/// daratech about 1% of the normals lie 60° to 90° from the plane of their
/// merged neighbourhood, in patches that lean the same way, and the fit
/// grows a handle or a burr at each. An exact normal can lie as far from a
/// plane fitted across a crease, a thin part or a sparse curve, but it
/// then has a face of its own (its neighbours on its side lie in its
/// tangent plane) or its neighbours' normals turn away from it (they
/// follow the shape). A stray normal has neither: all three tests below.
struct Stray_normal_options {
  /// Farther than this (degrees) from the normal of the plane fitted to
  /// its plane_k nearest (PCA);
  double plane_angle = 60;
  /// fewer than tangent_share of its `neighbours` nearest within
  /// tangent_angle (degrees) of its own tangent plane (measured: below 0.3
  /// for most of daratech's candidates, above for most of fandisk's exact
  /// crease normals);
  double tangent_angle = 15;
  double tangent_share = 0.4;
  /// and nearer than this (degrees) to the axis its `neighbours` nearest
  /// normals share (sign-free: the principal direction of the sum of
  /// n_j n_jᵀ). Without this test, the sparse assignment files lose
  /// accuracy (luigi.off F@1% 0.9978 to 0.9954); on daratech's scans
  /// 20° keeps a handle on one of four seeds, 30° to 60° give the
  /// reference's genus on all (doc/scans.md).
  double patch_angle = 40;
  std::size_t neighbours = 12;
  /// The plane's neighbour count; 0: Normal_estimation_options::auto_k(),
  /// 12 on clean input and more on noisy (a caller that screens and then
  /// replaces can read it once).
  int plane_k = 0;
  /// Only where an evenly strided subset of at most screen_samples points
  /// (every point of a smaller cloud) holds at least screen_share stray
  /// normals are they replaced (0 samples: always). Fewer strays than that do not change the mesh (the
  /// exact samples of doc/scans.md: 0 to 0.05%), and the whole test costs
  /// a neighbour search per point.
  std::size_t screen_samples = 4000;
  double screen_share = 0.001;
  void validate() const;  ///< \throws Error
};

/// \brief The screen of Stray_normal_options::screen_samples alone: whether
/// `cloud` has enough stray normals to replace, so that a caller copies a
/// cloud only where replace_stray_normals() would change it. `index` is a
/// Point_index over cloud.points.
/// \throws Error on invalid options or an index of another size.
bool may_have_stray_normals(const Point_cloud& cloud, const Point_index& index,
                            const Stray_normal_options& options = {});

/// \brief Replaces every stray normal of `cloud` (see Stray_normal_options)
/// by the normal of its neighbourhood's plane, on the side that the
/// non-stray normals among its `neighbours` nearest favour, and returns how
/// many it replaced. Zero and non-finite normals are left alone and do not
/// vote. Deterministic, and the same for any thread count. `index` is a
/// Point_index over cloud.points.
/// \throws Error on invalid options or an index of another size.
std::size_t replace_stray_normals(Point_cloud& cloud, const Point_index& index,
                                  const Stray_normal_options& options = {});

/// The same, with a kd-tree of its own.
std::size_t replace_stray_normals(Point_cloud& cloud, const Stray_normal_options& options = {});

}  // namespace mlsurf
