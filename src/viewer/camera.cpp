#include "camera.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace mlsurf::viewer {

void Orbit_camera::frame(const Box& box) {
  const auto c = box.center();
  target_ = {c[0], c[1], c[2]};
  scale_ = std::max(box.diagonal(), 1e-12);
  // The bounding sphere (radius diagonal/2) fills the vertical field of view.
  distance_ = 0.5 * scale_ / std::sin(0.5 * fov_y) * 1.05;
  yaw_ = 0.6;
  pitch_ = 0.35;
}

void Orbit_camera::rotate(double dx, double dy) {
  yaw_ -= 0.008 * dx;
  pitch_ = std::clamp(pitch_ + 0.008 * dy, -1.55, 1.55);
}

void Orbit_camera::pan(double dx, double dy, int viewport_height) {
  const Eigen::Matrix4f v = view();
  const Eigen::Vector3d right(v(0, 0), v(0, 1), v(0, 2)), up(v(1, 0), v(1, 1), v(1, 2));
  const double per_pixel = 2 * distance_ * std::tan(0.5 * fov_y) / std::max(viewport_height, 1);
  target_ += per_pixel * (-dx * right + dy * up);
}

void Orbit_camera::zoom(double steps) { distance_ = std::clamp(distance_ * std::pow(0.9, steps), 1e-3 * scale_, 100 * scale_); }

Eigen::Vector3f Orbit_camera::eye() const {
  const Eigen::Vector3d offset(std::cos(pitch_) * std::sin(yaw_), std::sin(pitch_), std::cos(pitch_) * std::cos(yaw_));
  return (target_ + distance_ * offset).cast<float>();
}

Eigen::Matrix4f Orbit_camera::view() const {
  const Eigen::Vector3f e = eye(), t = target_.cast<float>();
  const Eigen::Vector3f f = (t - e).normalized();
  const Eigen::Vector3f s = f.cross(Eigen::Vector3f::UnitY()).normalized();
  const Eigen::Vector3f u = s.cross(f);
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(e);
  m(1, 3) = -u.dot(e);
  m(2, 3) = f.dot(e);
  return m;
}

Eigen::Matrix4f Orbit_camera::projection(double aspect) const {
  // Generous planes: the grid view reaches a support radius beyond the data.
  const float near_plane = float(std::max(distance_ - 2 * scale_, 1e-2 * distance_));
  const float far_plane = float(distance_ + 3 * scale_);
  const float f = float(1.0 / std::tan(0.5 * fov_y));
  Eigen::Matrix4f p = Eigen::Matrix4f::Zero();
  // The field of view is fov_y across the narrower side, so a framed object
  // fits a tall pane (side by side) as well as a wide one.
  p(0, 0) = aspect >= 1 ? f / float(aspect) : f;
  p(1, 1) = aspect >= 1 ? f : f * float(aspect);
  p(2, 2) = (far_plane + near_plane) / (near_plane - far_plane);
  p(2, 3) = 2 * far_plane * near_plane / (near_plane - far_plane);
  p(3, 2) = -1;
  return p;
}

}  // namespace mlsurf::viewer
