#include "visform/render/camera.hpp"

#include <cmath>

namespace visform::render {

Intrinsics Intrinsics::fromFov(int width, int height, double hfovRad) {
  Intrinsics k;
  k.fx = 0.5 * width / std::tan(0.5 * hfovRad);
  k.fy = k.fx;
  k.cx = 0.5 * (width - 1);
  k.cy = 0.5 * (height - 1);
  return k;
}

Eigen::Matrix3d Intrinsics::K() const {
  Eigen::Matrix3d m;
  m << fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0;
  return m;
}

Eigen::Isometry3d robotToWorld(const core::Pose2& robot) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(robot.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(robot.x, robot.y, 0.0);
  return t;
}

Eigen::Isometry3d cameraWorldPose(const core::Pose2& robot, const CameraMount& mount, double pan) {
  const Eigen::Vector2d c = robot.ahead(mount.d);
  const double psi = robot.theta + pan;
  const Eigen::Vector3d forward(std::cos(psi), std::sin(psi), 0.0);
  const Eigen::Vector3d right(std::sin(psi), -std::cos(psi), 0.0);
  const Eigen::Vector3d down(0.0, 0.0, -1.0);
  // Tilt: rotate forward towards down about the camera x axis.
  const double ct = std::cos(mount.tilt);
  const double st = std::sin(mount.tilt);
  Eigen::Matrix3d r;
  r.col(0) = right;
  r.col(1) = ct * down - st * forward;
  r.col(2) = ct * forward + st * down;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  t.translation() = Eigen::Vector3d(c.x(), c.y(), mount.height);
  return t;
}

std::optional<Eigen::Vector2d> project(const Intrinsics& k,
                                       const Eigen::Isometry3d& world_from_camera,
                                       const Eigen::Vector3d& p) {
  const Eigen::Vector3d c = world_from_camera.inverse() * p;  // eq 4.17
  if (c.z() <= 0.0) return std::nullopt;
  return Eigen::Vector2d(k.fx * c.x() / c.z() + k.cx, k.fy * c.y() / c.z() + k.cy);  // eq 4.18
}

Eigen::Matrix4d glProjection(const Intrinsics& k, int width, int height, double near_clip,
                             double far_clip) {
  // Window x = u + 0.5 (pixel i spans [i, i+1] in GL window coordinates) and
  // ndc = 2·window/size − 1. Rows: v = 0 must land in the first row that
  // glReadPixels returns (window y in [0, 1]), so ndc_y grows with v; the
  // image is then read top row first with no flip. The thesis' K_OGL (after
  // eq 4.26) prints d_n − d_l where d_r − d_l is meant; we do not need it: the
  // frustum here is derived from K directly.
  const double w = width;
  const double h = height;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = 2.0 * k.fx / w;
  p(0, 2) = 2.0 * (k.cx + 0.5) / w - 1.0;
  p(1, 1) = 2.0 * k.fy / h;
  p(1, 2) = 2.0 * (k.cy + 0.5) / h - 1.0;
  p(2, 2) = (far_clip + near_clip) / (far_clip - near_clip);
  p(2, 3) = -2.0 * far_clip * near_clip / (far_clip - near_clip);
  p(3, 2) = 1.0;
  return p;
}

}  // namespace visform::render
