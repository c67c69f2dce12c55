// mlsurf: the scales a point cloud carries: its sampling spacing and its noise.
#pragma once
#include <mlsurf/point_index.h>

#include <cstddef>
#include <vector>

namespace mlsurf {

/// \brief Scatter across the surface at `points`: for each, the
/// root-mean-square residual of a quadric height field z = a + bx + cy +
/// dx² + exy + fy², fitted by least squares to it and its `k` nearest indexed
/// points in their principal frame, scaled by √(m / (m − 6)) for the m
/// points and six coefficients fitted. A quadric follows a smooth surface's
/// curvature, so on a surface sampled finer than its features what is left
/// is the noise: about σ for Gaussian noise of σ per axis (tested on spheres
/// and tori). Where the neighbourhood spans features it cannot follow
/// (sparse samples, creases, sheets closer than the neighbourhood), the
/// residual is shape, not noise, and grows quickly with k.
std::vector<double> point_scatter(const Point_index& index, const std::vector<std::size_t>& points, std::size_t k);

/// The noise of a cloud, and whether it is noise at all.
struct Noise_estimate {
  /// Neighbourhood sizes of the two scales. Noise leaves a residual that
  /// hardly changes with k (it rises a little as fewer neighbours are
  /// picked for lying close across the surface, which is why σ is read at
  /// the larger size); a shape the quadric cannot follow leaves one that
  /// grows about as k^1.5.
  static constexpr std::size_t small_k = 24, large_k = 96;
  /// Above this growth of the scatter from small_k to large_k the scatter is
  /// shape, not noise. Measured: noisy samples and virtual scans 1.1 to 1.9,
  /// exact samples 2.5 (the 500-point bunny) to 15 (doc/scans.md).
  static constexpr double shape_growth = 2.0;
  double sigma = 0;        ///< the median scatter at large_k: the noise σ where is_noise()
  double small_scale = 0;  ///< the median scatter at small_k
  /// True when the scatter is noise: it grows less than shape_growth × from
  /// small_k to large_k (an exact sample has next to none at small_k and
  /// much more at large_k).
  bool is_noise() const { return small_scale > 0 && sigma < shape_growth * small_scale; }
  /// sigma / small_scale: how the scatter grows with the neighbourhood.
  double growth() const { return small_scale > 0 ? sigma / small_scale : 0; }
};

/// \brief The medians of point_scatter() at both scales, over an evenly
/// strided subset of at most `samples` indexed points (all of them in a
/// smaller cloud), so it costs the same on any cloud size. Deterministic.
/// A cloud of at most large_k points gets no reading (both zero: no noise).
Noise_estimate estimate_noise(const Point_index& index, std::size_t samples = 4000);

}  // namespace mlsurf
