// mlsurf: normal estimation and orientation for raw scans.
#pragma once
#include <mlsurf/point_index.h>
#include <mlsurf/types.h>

#include <functional>
#include <string>
#include <vector>

namespace mlsurf {

struct Normal_estimation_options {
  enum class Method {
    pca,  ///< smallest eigenvector of the k-neighbour covariance (as CGAL::pca_estimate_normals fits it)
    /// Normal of a quadric fitted to the k nearest (CGAL::Monge_via_jet_fitting,
    /// as CGAL::jet_estimate_normals, but in parallel and with the point
    /// itself as the fit's origin): follows curved patches and creases.
    jet,
    /// The jet where auto_k() is 12 (no noise, or noise well within the
    /// spacing) and k ≥ 12; PCA elsewhere, whose wider neighbourhoods
    /// average the noise. The jet follows creases and thin plates more
    /// closely (a 50k sample of daratech: 3.7° from the mesh's normals on
    /// average against 5.1°). With Orientation::automatic the signs are
    /// those of the tree of PCA normals, unless the tree of the jet's leaves
    /// fewer than half as many doubtful points (that daratech sample: 0.05%
    /// flipped against 0.10%); the choice of WNNC reads the PCA tree too, as
    /// measured (doc/normals.md).
    automatic
  };
  enum class Orientation {
    /// Propagate along a minimum spanning tree of the k-neighbour graph whose
    /// edge cost also penalises edges that leave the tangent planes
    /// (1 − |nᵢ·nⱼ| + |nᵢ·e| + |nⱼ·e|, e the unit edge). Hoppe's cost alone
    /// (1 − |nᵢ·nⱼ|) is cheapest between the two sides of a thin part, whose
    /// normals are parallel, and jumps across; this cost does not. The tree
    /// grows from seeds whose side a flood fill of a voxelisation settles (the
    /// first free cell along +n is outside, along −n enclosed), so a wrong turn
    /// stays local; a component no seed reaches starts
    /// from its point farthest from the centroid, pointed away.
    mst,
    cgal_mst,   ///< CGAL::mst_orient_normals (Hoppe et al. 1992), for comparison
    /// Winding-number normal consistency (Lin, Shi, Liu 2024): a global
    /// solve in which each normal is the gradient of the winding number of
    /// all of them. It gives the whole normal (the estimator and k are not
    /// used). More accurate than the tree on sparse samples, less where two
    /// sheets nearly touch, and several times slower (doc/normals.md).
    wnnc,
    viewpoint,  ///< point each normal towards `viewpoint` (a scanner position)
    reference,  ///< agree with the cloud's existing normals (re-estimating untrusted ones)
    none,       ///< keep the estimator's arbitrary signs
    /// The tree, and WNNC too where the tree leaves more than
    /// auto_low_share of the points with an orientation_confidence() below
    /// auto_low_confidence on input without noise: the one that leaves
    /// fewer than half as many such points is kept. The sparse samples the
    /// tree gets wrong are those WNNC gets right (bunny-500.off 9.8% flipped
    /// against 0.2%), and WNNC's cut widths, set in spacings, do not suit
    /// noisy or misregistered input, where the tree is kept (doc/normals.md).
    automatic
  };
  Method method = Method::automatic;
  Orientation orientation = Orientation::automatic;
  static constexpr double auto_low_confidence = 0.25;
  static constexpr double auto_low_share = 0.002;
  /// Neighbours per point, for the estimate and the MST graph; 0 (the
  /// default) chooses it from the data (auto_k()), of which the MST graph
  /// takes at most 24.
  int k = 0;
  Point viewpoint = CGAL::ORIGIN;
  /// Called from the calling thread with the share done, 0..1, where the
  /// work is long enough to show (Orientation::wnnc, after each iteration);
  /// returning false cancels, and estimate_normals() throws Cancelled.
  std::function<bool(double fraction)> progress;

  /// The k that 0 stands for: 12 where estimate_noise() finds no noise
  /// (CGAL's examples use 12 to 24; enough on clean samples), else enough
  /// neighbours that their radius is
  /// about 5σ, k = 25π(σ/s)² with s the mean spacing, within 12..192.
  /// Twelve neighbours fit the noise rather than the surface once σ nears a
  /// spacing (doc/normals.md).
  static int auto_k(const std::vector<Point>& points);
  static int auto_k(const Point_index& index);  ///< the same, on a tree already built
  void validate() const;  ///< \throws Error
  static Method parse_method(const std::string& name);            ///< \throws Error
  static Orientation parse_orientation(const std::string& name);  ///< \throws Error
  static const char* method_name(Method method);                  ///< as parse_method() reads it
  static const char* orientation_name(Orientation orientation);   ///< as parse_orientation() reads it
};

struct Normal_estimation_report {
  std::size_t points = 0;
  /// Points CGAL's MST could not reach (left with the estimator's sign);
  /// always 0 for Orientation::mst, which seeds every component.
  std::size_t unoriented = 0;
  std::size_t components = 0;  ///< of the neighbour graph (Orientation::mst)
  int k = 0;                   ///< the neighbour count used (options.k, or auto_k() for 0; 0 for wnnc)
  /// The estimator whose directions the normals have: the options', or what
  /// Method::automatic chose (pca or jet); unused for wnnc.
  Normal_estimation_options::Method method = Normal_estimation_options::Method::pca;
  /// The orientation used: the options', or what Orientation::automatic chose.
  Normal_estimation_options::Orientation orientation = Normal_estimation_options::Orientation::mst;
};

/// \brief Replaces the cloud's normals with estimated, oriented unit normals.
/// Attributes stay aligned with their points, although CGAL's MST reorders
/// its input internally. With Orientation::reference the cloud must already
/// hold normals; they are used as the reference and then replaced.
/// \throws Error for fewer than k + 1 points or a reference orientation
///   without normals; Cancelled when options.progress asks.
Normal_estimation_report estimate_normals(Point_cloud& cloud, const Normal_estimation_options& options = {});

/// \brief Flips `normals` (one per point, any signs, for example from CGAL's
/// pca_estimate_normals or jet_estimate_normals) into one consistent, outward
/// orientation, as Orientation::mst does after the estimate; orients every
/// point. Returns the number of components of the k-neighbour graph.
/// \throws Error when the sizes differ, k < 1, or there are not more than k points.
std::size_t orient_normals(const std::vector<Point>& points, std::vector<Vector>& normals, int k = 12);

/// \brief How firmly each normal agrees with the orientation of the cloud
/// around it: w(p − δn) − w(p + δn), where w is the winding number of the
/// oriented cloud (internal::Winding_number) and δ half its mean spacing.
/// About ½ where p sits on a consistently oriented, closed part of the
/// sample (0.27 to 1.06 on a 4000-point sphere), nearer 0 where the field
/// cannot tell (parts thinner than δ, open borders, sparse sampling), and
/// negative where p's normal points against its neighbourhood (−0.43 to
/// −0.14 for single flipped normals on that sphere). It rates any
/// orientation, however it was found.
/// \throws Error when the sizes differ, a normal is zero or not finite, or
///   there are 8 points or fewer.
std::vector<double> orientation_confidence(const std::vector<Point>& points, const std::vector<Vector>& normals);

/// Angles between estimated normals and reference ones, in degrees.
struct Normal_comparison {
  double mean = 0, median = 0, p95 = 0;  ///< of the angle, 0..180
  double flipped_fraction = 0;           ///< share of angles above 90°
};

/// \throws Error when the sizes differ or are zero.
Normal_comparison compare_normals(const std::vector<Vector>& estimated, const std::vector<Vector>& reference);

}  // namespace mlsurf
