// The generalised winding number of an oriented point cloud.
#pragma once
#include <mlsurf/types.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace mlsurf::internal {

/// \brief w(x) = Σ a_i (p_i − x)·n_i / (4π‖p_i − x‖³): the solid angle the
/// oriented points subtend at x, as a fraction of the sphere (Barill,
/// Dickson, Schmidt, Levin, Jacobson 2018, "Fast winding numbers for soups
/// and clouds"). About 1 inside a closed sampled surface and 0 outside; across
/// a hole in the sample it goes from one to the other as the harmonic
/// closure of the sampled part, much as a Poisson indicator does, so w = ½
/// caps the hole near its rim.
///
/// a_i, the area each point stands for, is π r²/k with r the distance to
/// its k = 8th neighbour (the density estimate of its neighbourhood). The
/// kernel is softened within √(a_i/π) of p_i, so w is smooth and bounded
/// near the samples. Sums run over a kd-tree of the points (median splits on
/// the widest axis, leaves of at most 16): a node whose points all lie within
/// r of their area-weighted centre c and is farther than β·r from x
/// contributes the first two terms of its expansion about c (the dipole
/// (c − x)·Σ a_i n_i / (4π‖c − x‖³) and the term of Σ a_i n_i (p_i − c)ᵀ)
/// instead of its points. The traversal is fixed by x and the tree, so w(x) is the same bits
/// however it is called.
class Winding_number {
 public:
  /// The k of a_i.
  static constexpr std::size_t area_neighbours = 8;

  /// `normals` are unit; `kth_distances[i]` is the distance from points[i]
  /// to its area_neighbours-th nearest other point (neighbour_distances()).
  Winding_number(const std::vector<Point>& points, const std::vector<Vector>& normals,
                 const std::vector<double>& kth_distances);

  /// w(x); ∇w(x) into *gradient when it is not null.
  double operator()(const Point& x, Vector* gradient = nullptr) const;
  /// w at xs[0..n) into w[0..n) (and ∇w into gradients, unless null).
  void evaluate(const Point* xs, std::size_t n, double* w, Vector* gradients) const;

 private:
  struct Node {
    double centre[3];
    double dipole[3];  // Σ a_i n_i
    double moment[9];  // Σ a_i n_i (p_i − c)ᵀ, row-major: the next term of the expansion
    double radius2;    // (β · radius)², the far-field threshold
    std::uint32_t begin, end;
    std::int32_t left = -1, right = -1;  // children, −1 at a leaf
  };
  struct Oriented_areas {  // the input, while building
    const std::vector<Point>& points;
    const std::vector<Vector>& normals;
    const std::vector<double>& areas;  // a_i
  };
  struct Batch;
  void visit(std::int32_t id, std::size_t depth, Batch& batch, bool gradient) const;
  static std::uint32_t subtree_nodes(std::uint32_t count);
  void build(std::int32_t id, std::uint32_t begin, std::uint32_t end, std::vector<std::uint32_t>& order,
             const Oriented_areas& in, int depth);

  std::vector<Node> nodes_;
  // The points in tree order: position, a_i n_i, softening² (a_i / π).
  std::vector<double> px_, py_, pz_, anx_, any_, anz_, soft2_;
};

}  // namespace mlsurf::internal
