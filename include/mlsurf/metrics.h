// mlsurf: how close a reconstruction is to a reference surface, in the field's conventions.
#pragma once
#include <mlsurf/types.h>

#include <cstdint>
#include <string>
#include <vector>

namespace mlsurf {

struct Metric_options {
  /// Area-uniform samples drawn on each surface (100k as in Occupancy Networks
  /// and most later benchmarks).
  std::size_t samples = 100000;
  std::uint64_t seed = 2;
  /// F-score thresholds τ as fractions of the reference's longest bounding-box side.
  std::vector<double> f_score_fractions{0.005, 0.01, 0.02};
  int threads = 0;  ///< 0: all cores
  void validate() const;  ///< \throws Error
};

/// Distances from the samples of one surface to the other surface.
struct One_way_distance {
  double mean = 0, rms = 0;
  double max = 0;  ///< one-sided Hausdorff over the samples (a lower bound of the continuous one)
  /// Mean |n_a · n_b| between a sample's normal and the normal of the closest
  /// triangle (or sample) on the other surface; 1 is perfect.
  double normal_consistency = 0;
  /// Mean n_a · n_b without the absolute value: below normal_consistency when
  /// parts of a surface face the wrong way.
  double oriented_normal_consistency = 0;
  std::vector<double> within;  ///< share of samples within each τ
};

struct F_score {
  double fraction = 0, tau = 0;  ///< τ relative to the reference's size, and absolute
  double precision = 0, recall = 0, f = 0;
};

/// \brief The usual comparison of a reconstruction R with a reference S.
///
/// accuracy = R → S, completeness = S → R; Chamfer L1 = ½(mean_acc + mean_comp),
/// Chamfer L2 = ½(rms_acc² + rms_comp²) (mean squared distances, not their
/// roots); Hausdorff = max of both one-sided maxima; normal consistency = the
/// mean of both directions; F-score = 2PR/(P + R) with precision P = share of
/// R's samples within τ of S, recall = share of S's samples within τ of R.
struct Surface_metrics {
  /// "point-to-triangle": exact distances from samples to the other mesh's
  /// triangles (a CGAL AABB tree), what compare_meshes() measures;
  /// "point-to-point": sample-to-nearest-sample, what sampling_floor() measures.
  std::string distance;
  std::size_t samples = 0;
  double reference_size = 0;  ///< longest bounding-box side of the reference
  One_way_distance accuracy, completeness;
  double chamfer_l1 = 0, chamfer_l2 = 0, hausdorff = 0, normal_consistency = 0;
  std::vector<F_score> f_scores;

  /// The F-score at that fraction of the reference's size. \throws Error if not measured.
  const F_score& f_score_at(double fraction) const;
  /// A JSON object; `indent` spaces before each of its lines but the first.
  std::string to_json(int indent = 0) const;
};

/// \brief Exact point-to-triangle metrics of `reconstruction` against
/// `reference`: both are sampled area-uniformly, each sample's distance to
/// the other mesh is found with a CGAL AABB tree.
/// \throws Error when either mesh has no area.
Surface_metrics compare_meshes(const Triangle_mesh& reconstruction, const Triangle_mesh& reference,
                               const Metric_options& options = {});

/// \brief The reference against an independent resampling of itself, measured
/// sample to sample. The exact metrics of compare_meshes() would be 0 for a
/// perfect reconstruction; this floor is what sample-based metrics (as most
/// papers and Open3D's compute_point_cloud_distance report) cannot go below
/// with this many samples, the scale under which differences mean nothing.
Surface_metrics sampling_floor(const Triangle_mesh& reference, const Metric_options& options = {});

/// How far a point set lies from a reference surface.
struct Point_set_distance {
  std::size_t points = 0;
  double mean = 0, rms = 0, max = 0;  ///< each point's exact distance to the reference's triangles
  /// Mean angle in degrees between each point's normal and its closest
  /// triangle's, as lines (0..90: a flipped normal counts as right), and the
  /// mean of the signed cosines (1: every normal on the triangles' side).
  /// Both 0 for points without normals.
  double mean_normal_angle = 0, oriented_normal_consistency = 0;
};

/// \brief The exact distance from every point of `points` to the triangles
/// of `reference` (a CGAL AABB tree), and its normals' angles to theirs: how
/// well a smoothing or a resampling keeps to a known surface.
/// \throws Error when the reference has no area or `points` is empty.
Point_set_distance point_set_distance(const Point_cloud& points, const Triangle_mesh& reference, int threads = 0);

/// \brief Pairs of triangles that intersect other than along a shared edge or
/// vertex, by CGAL::Polygon_mesh_processing::self_intersections. Triangles
/// with a repeated vertex index are left out (analyze_topology counts them).
std::size_t count_self_intersections(const Triangle_mesh& mesh);

}  // namespace mlsurf
