// mlsurf: analytic shapes with exact signed distances, and oriented samples of them.
#pragma once
#include <mlsurf/types.h>

#include <CGAL/Bbox_3.h>

#include <cstdint>
#include <memory>
#include <random>
#include <string>

namespace mlsurf {

/// \brief A closed surface with an exact signed distance (negative inside):
/// the project's own ground truth for tests and the demo.
class Analytic_shape {
 public:
  virtual ~Analytic_shape() = default;
  virtual std::string name() const = 0;
  virtual double signed_distance(const Point& x) const = 0;
  virtual int genus() const = 0;
  virtual CGAL::Bbox_3 bbox() const = 0;
  /// Draws a point area-uniformly on the surface, with its outward normal.
  virtual void sample(std::mt19937_64& rng, Point& p, Vector& n) const = 0;
};

/// Sphere of radius `radius` at the origin (genus 0).
std::unique_ptr<Analytic_shape> make_sphere(double radius = 1.0);
/// Torus around the z axis: tube radius `minor` at distance `major` (genus 1).
std::unique_ptr<Analytic_shape> make_torus(double major = 1.0, double minor = 0.4);
/// Axis-aligned box with half sides `hx`, `hy`, `hz`: sharp edges and corners (genus 0).
std::unique_ptr<Analytic_shape> make_box(double hx = 1.0, double hy = 0.7, double hz = 0.5);
/// "sphere", "torus" or "box". \throws Error on another name.
std::unique_ptr<Analytic_shape> make_shape(const std::string& name);

struct Sample_options {
  std::size_t count = 10000;
  std::uint64_t seed = 1;
  double noise = 0;             ///< Gaussian position noise, σ as a fraction of the bbox diagonal
  double outlier_fraction = 0;  ///< share of points replaced by uniform points in the padded bbox
};

/// \brief An oriented point cloud drawn area-uniformly from `shape`, with a
/// fixed seed: the same options give the same cloud on every run.
Point_cloud sample_shape(const Analytic_shape& shape, const Sample_options& options = {});

}  // namespace mlsurf
