#pragma once
// The pinhole camera of §4.3.1 (eq 4.17–4.20, ideal: k = l = 1, θs = 90°) in
// OpenCV's convention, and where a robot's camera sits (§2.1: d ahead of the
// axle, on a pan joint θp).
//
// Camera frame (OpenCV): x right, y down, z forward. Pixel coordinates put
// the centre of pixel (i, j) at u = i, v = j, v growing downwards, so
// u = fx·x/z + cx, v = fy·y/z + cy, exactly what cv::projectPoints gives.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

#include "visform/core/se2.hpp"

namespace visform::render {

struct Intrinsics {
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;

  // Square pixels, principal point at the image centre ((w-1)/2, (h-1)/2),
  // fx = (w/2) / tan(hfov/2).
  static Intrinsics fromFov(int width, int height, double hfovRad);
  Eigen::Matrix3d K() const;  // eq 4.20 with θs = π/2 (and v downwards)
};

// Where a robot carries its camera. The camera looks along the robot heading
// turned by the pan angle θp, tilted down by `tilt`.
struct CameraMount {
  double d = 0.0;        // m ahead of the axle (0: Scorpion, > 0: TXT)
  double height = 0.28;  // m above the floor; default = the default marker centre height
  double tilt = 0.0;     // rad, positive looks down
};

// World pose of a robot's frame: rotation θ about z, translation (x, y, 0).
Eigen::Isometry3d robotToWorld(const core::Pose2& robot);

// World-from-camera transform (OpenCV axes) of a camera mounted on `robot`
// with pan angle `pan` (rad, positive turns left).
Eigen::Isometry3d cameraWorldPose(const core::Pose2& robot, const CameraMount& mount, double pan);

// Pixel of world point `p` seen by a camera at `world_from_camera`; nullopt when
// the point is not in front of the camera (z <= 0). Not clipped to the image.
std::optional<Eigen::Vector2d> project(const Intrinsics& k,
                                       const Eigen::Isometry3d& world_from_camera,
                                       const Eigen::Vector3d& p);

// The OpenGL clip-space projection equivalent to `k` for a width×height image
// whose rows are read back top row first (eq 4.24–4.26 with the frustum of
// §4.3.2 replaced by K itself). Applied to OpenCV camera coordinates (x, y, z,
// 1) it gives clip coordinates with w = z and depth in [-1, 1] over
// [near_clip, far_clip].
Eigen::Matrix4d glProjection(const Intrinsics& k, int width, int height, double near_clip,
                             double far_clip);

}  // namespace visform::render
