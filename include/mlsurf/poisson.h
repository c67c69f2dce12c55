// mlsurf: CGAL's Poisson reconstruction, with the same report as the MLS path.
#pragma once
#include <mlsurf/reconstruct.h>

namespace mlsurf {

/// \brief The surface-mesher parameters of CGAL's Poisson example, in units
/// of the average spacing (CGAL::compute_average_spacing, 6 neighbours).
/// We keep the example's values: they are what CGAL's users compare against,
/// and they work across scales because they are relative.
struct Poisson_options {
  double sm_angle = 20.0;     ///< minimum triangle angle, degrees
  double sm_radius = 30.0;    ///< maximum surface Delaunay ball radius, × spacing
  double sm_distance = 0.375; ///< maximum distance to the implicit surface, × spacing
  void validate() const;      ///< \throws Error
};

/// \brief CGAL::Poisson_reconstruction_function, meshed by
/// CGAL::make_surface_mesh, as in CGAL's Poisson example.
///
/// CGAL 5.5's Poisson can abort on small or flat inputs (a precondition in
/// Triangulation_utils_3.h fails on the 642-point sphere.off). So it runs in a
/// child process: a crash there becomes an Error for this method, and the
/// caller carries on. Reconstruction::function and Reconstruction::values stay null.
/// \throws Error when the cloud cannot be reconstructed or CGAL fails.
Reconstruction reconstruct_poisson(const Point_cloud& cloud, const Poisson_options& options = {});

}  // namespace mlsurf
