// mlsurf: the scales a point cloud carries: its sampling spacing and its noise.
#pragma once
#include <mlsurf/point_index.h>

#include <cstddef>
#include <vector>

namespace mlsurf {

/// \brief Noise σ at `points`: for each, the root-mean-square residual of a
/// quadric height field z = a + bx + cy + dx² + exy + fy², fitted by least
/// squares to it and its `k` nearest indexed points in their principal frame,
/// scaled by √(m / (m − 6)) for the m points and six coefficients fitted.
/// A quadric follows a smooth surface's curvature, so what is left is the
/// scatter across the surface: for Gaussian noise of σ per axis on a smooth
/// surface sampled finer than its curvature, about σ (tested on spheres);
/// for an exact sample, a small fraction of the spacing. Creases and
/// sheets closer than the neighbourhood raise it locally, which is why
/// estimate_noise() takes a median.
std::vector<double> point_noise(const Point_index& index, const std::vector<std::size_t>& points,
                                std::size_t k = 96);

/// \brief The cloud's noise σ: the median of point_noise() over an evenly
/// strided subset of at most `samples` indexed points (all of them in a
/// smaller cloud), so it costs the same on any cloud size. Deterministic.
double estimate_noise(const Point_index& index, std::size_t samples = 20000, std::size_t k = 96);

}  // namespace mlsurf
