#pragma once
// Planar rigid transforms: a robot pose q = (x, y, theta) in the world frame.

#include <Eigen/Core>

namespace visform::core {

struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;  // heading, wrapped to (-pi, pi]

  Eigen::Vector2d position() const { return {x, y}; }

  // this ∘ other: `other` expressed in this frame, mapped to the parent frame.
  Pose2 compose(const Pose2& other) const;
  Pose2 inverse() const;
  // Maps a point from this frame to the parent frame.
  Eigen::Vector2d transform(const Eigen::Vector2d& p) const;
  // Maps a point from the parent frame into this frame.
  Eigen::Vector2d inverseTransform(const Eigen::Vector2d& p) const;
  // The point `d` metres ahead of the origin along the heading (the camera of §2.1).
  Eigen::Vector2d ahead(double d) const;

  bool isFinite() const;
};

// Pose of b expressed in the frame of a: a⁻¹ ∘ b.
Pose2 relative(const Pose2& a, const Pose2& b);

double distance(const Pose2& a, const Pose2& b);

}  // namespace visform::core
