// mlsurf viewer: an orbit camera around the data's centre, shared by both panes.
#pragma once
#include "scene.h"

#include <Eigen/Core>

namespace mlsurf::viewer {

class Orbit_camera {
 public:
  /// Looks at the box from a three-quarter view, the whole box in sight.
  void frame(const Box& box);
  void rotate(double dx_pixels, double dy_pixels);  ///< drag with the left button
  void pan(double dx_pixels, double dy_pixels, int viewport_height);  ///< right button
  void zoom(double wheel_steps);

  Eigen::Matrix4f view() const;
  Eigen::Matrix4f projection(double aspect) const;
  Eigen::Vector3f eye() const;

 private:
  Eigen::Vector3d target_{0, 0, 0};
  double distance_ = 3, yaw_ = 0.6, pitch_ = 0.35, scale_ = 1;
  static constexpr double fov_y = 0.6;  // radians
};

}  // namespace mlsurf::viewer
