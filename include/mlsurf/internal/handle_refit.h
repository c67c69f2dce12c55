// mlsurf: a wider fit blended into the grid around a mesh's small handles.
#pragma once
#include <mlsurf/internal/grid_values.h>
#include <mlsurf/internal/small_handles.h>

#include <array>
#include <cstdint>
#include <vector>

namespace mlsurf::internal {

/// \brief Where a refit at a wider radius replaces the first fit: the
/// windows of Small_handles, each a box two blocks a side, and a smooth
/// ramp around them. The refit's weight is 1 within a window and falls as
/// a smoothstep of the distance to the nearest window, to 0 at `ramp`
/// beyond it; the grid takes (1 − t)·f + t·f′. Marching cubes closes a
/// mesh whatever the node values, so the blend keeps it closed, and the
/// ramp keeps its seam smooth: the two fits differ by a fraction of a
/// spacing away from the handles.
class Handle_refit {
 public:
  Handle_refit(const Small_handles& handles, double ramp);

  bool empty() const { return boxes_.empty(); }
  /// The refit's weight at x, and its gradient into `gradient` where asked.
  double weight(const Point& x, Vector* gradient = nullptr) const;
  /// The blended function (1 − t)·f + t·f′ at x from both fits' values
  /// there, and its gradient (1 − t)·∇f + t·∇f′ + (f′ − f)·∇t into
  /// `gradient` where asked (then `g` and `g_refit` are ∇f and ∇f′).
  double blend(const Point& x, double f, double f_refit, const Vector& g, const Vector& g_refit,
               Vector* gradient) const;
  /// The sorted keys of `values`' evaluated bricks (not uniform ones: the
  /// band's shell and the regions beyond keep their signs) where the
  /// weight is above 0 at some point of the brick's box.
  std::vector<std::uint64_t> bricks(const Grid_values& values) const;
  /// Blends the first fit's values into `refit`'s at the nodes of `keys`
  /// (both grids allocate them as evaluated bricks): refit ← (1 − t)·first
  /// + t·refit, t the weight at the node.
  void blend(const Grid_values& first, Grid_values& refit, const std::vector<std::uint64_t>& keys,
             int threads = 0) const;
  /// Swaps the values of the bricks `keys` between two grids that both
  /// allocate them as evaluated bricks: a blend goes into the grid, and
  /// the values it replaced wait in the other, to go back if it is not kept.
  static void swap(Grid_values& a, Grid_values& b, const std::vector<std::uint64_t>& keys);

 private:
  using Box = std::array<double, 6>;  // low x, y, z, high x, y, z
  // The weight from the boxes listed, and its gradient.
  double weight(const Point& x, const std::vector<std::uint32_t>& near, Vector* gradient) const;
  // The boxes within the ramp of `box`.
  std::vector<std::uint32_t> near(const Box& box) const;
  Box brick_box(const Grid_values& values, std::uint64_t key) const;

  std::vector<Box> boxes_;
  std::vector<std::uint32_t> all_;
  double ramp_;
};

}  // namespace mlsurf::internal
