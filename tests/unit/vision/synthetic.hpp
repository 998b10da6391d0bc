#pragma once
// Synthetic scenes shared by the vision tests: a camera K, marker-like point
// sets and random poses in front of the camera.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "visform/core/rng.hpp"
#include "visform/vision/pose.hpp"

namespace visform::vision::testing {

inline Eigen::Matrix3d testK() {
  Eigen::Matrix3d K;
  K << 520.0, 0.0, 320.0, 0.0, 520.0, 240.0, 0.0, 0.0, 1.0;
  return K;
}

// Corners of a square face of side s in the plane z = 0 of its own frame,
// then rotated about the vertical axis by yaw and shifted: two faces at
// +-45 degrees form a non-coplanar set like adjacent octagon faces.
inline std::vector<Eigen::Vector3d> faceCorners(double s, double yaw, const Eigen::Vector3d& c) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : {Eigen::Vector3d(-s / 2, -s / 2, 0), Eigen::Vector3d(s / 2, -s / 2, 0),
                        Eigen::Vector3d(s / 2, s / 2, 0), Eigen::Vector3d(-s / 2, s / 2, 0)}) {
    out.push_back(R * p + c);
  }
  return out;
}

inline std::vector<Eigen::Vector3d> twoFaces(double s) {
  auto a = faceCorners(s, 0.7854, Eigen::Vector3d(-0.6 * s, 0, 0.2 * s));
  const auto b = faceCorners(s, -0.7854, Eigen::Vector3d(0.6 * s, 0, 0.2 * s));
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// A pose that puts the object at distance `range` along a random ray within
// the central part of the field of view, turned about the camera's vertical
// axis by up to +-maxYaw and slightly tilted.
inline RigidPose randomPose(core::Rng& rng, double range, double maxYaw) {
  RigidPose pose;
  const double yaw = rng.uniform(-maxYaw, maxYaw);
  const double tilt = rng.uniform(-0.2, 0.2);
  const double roll = rng.uniform(-0.1, 0.1);
  pose.R = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()) *
            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()))
               .toRotationMatrix();
  const Eigen::Vector3d ray(rng.uniform(-0.35, 0.35), rng.uniform(-0.25, 0.25), 1.0);
  pose.t = ray.normalized() * range;
  return pose;
}

inline std::vector<Eigen::Vector2d> projectAll(const Eigen::Matrix3d& K, const RigidPose& pose,
                                               const std::vector<Eigen::Vector3d>& pts,
                                               core::Rng* rng = nullptr, double sigma = 0.0) {
  std::vector<Eigen::Vector2d> out;
  for (const auto& p : pts) {
    Eigen::Vector2d m = project(K, pose, p);
    if (rng) m += Eigen::Vector2d(rng->normal(0, sigma), rng->normal(0, sigma));
    out.push_back(m);
  }
  return out;
}

inline double rotationError(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return Eigen::AngleAxisd(A.transpose() * B).angle();
}

}  // namespace visform::vision::testing
