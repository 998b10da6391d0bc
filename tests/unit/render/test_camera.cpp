#include <gtest/gtest.h>

#include <cmath>

#include "visform/core/angles.hpp"
#include "visform/core/rng.hpp"
#include "visform/render/camera.hpp"

namespace visform::render {
namespace {

TEST(Camera, IntrinsicsFromFov) {
  const Intrinsics k = Intrinsics::fromFov(640, 480, core::deg2rad(60.0));
  EXPECT_NEAR(k.fx, 320.0 / std::tan(core::deg2rad(30.0)), 1e-9);
  EXPECT_EQ(k.fx, k.fy);
  EXPECT_DOUBLE_EQ(k.cx, 319.5);
  EXPECT_DOUBLE_EQ(k.cy, 239.5);
  // A ray at the half field of view lands on the outer edge of the last pixel.
  const Eigen::Vector3d p(std::tan(core::deg2rad(30.0)), 0.0, 1.0);
  EXPECT_NEAR(k.fx * p.x() / p.z() + k.cx, 639.5, 1e-9);
}

TEST(Camera, MountFollowsHeadingPanAndD) {
  const core::Pose2 robot{1.0, 2.0, core::kPi / 2};  // facing +y
  const CameraMount mount{0.1, 0.3, 0.0};
  const Eigen::Isometry3d T = cameraWorldPose(robot, mount, 0.0);
  EXPECT_TRUE(T.translation().isApprox(Eigen::Vector3d(1.0, 2.1, 0.3), 1e-12));
  EXPECT_TRUE(T.linear().col(2).isApprox(Eigen::Vector3d(0, 1, 0), 1e-12));   // z forward
  EXPECT_TRUE(T.linear().col(0).isApprox(Eigen::Vector3d(1, 0, 0), 1e-12));   // x right
  EXPECT_TRUE(T.linear().col(1).isApprox(Eigen::Vector3d(0, 0, -1), 1e-12));  // y down
  EXPECT_NEAR(T.linear().determinant(), 1.0, 1e-12);
  // Pan +90° turns the view to the robot's left (-x in the world here).
  const Eigen::Isometry3d P = cameraWorldPose(robot, mount, core::kPi / 2);
  EXPECT_TRUE(P.linear().col(2).isApprox(Eigen::Vector3d(-1, 0, 0), 1e-12));
  // Tilt looks down.
  const Eigen::Isometry3d D = cameraWorldPose(robot, CameraMount{0.1, 0.3, 0.2}, 0.0);
  EXPECT_NEAR(D.linear().col(2).z(), -std::sin(0.2), 1e-12);
}

TEST(Camera, ProjectIsThePinholeModel) {
  const Intrinsics k{500.0, 480.0, 300.0, 200.0};
  const Eigen::Isometry3d T = cameraWorldPose(core::Pose2{0, 0, 0}, CameraMount{0, 0.5, 0}, 0.0);
  // A point 2 m ahead, 0.2 m to the left, 0.1 m above the camera.
  const auto uv = project(k, T, Eigen::Vector3d(2.0, 0.2, 0.6));
  ASSERT_TRUE(uv.has_value());
  EXPECT_NEAR(uv->x(), 500.0 * (-0.2) / 2.0 + 300.0, 1e-9);
  EXPECT_NEAR(uv->y(), 480.0 * (-0.1) / 2.0 + 200.0, 1e-9);
  EXPECT_FALSE(project(k, T, Eigen::Vector3d(-1.0, 0.0, 0.5)).has_value());  // behind
}

TEST(Camera, GlProjectionAgreesWithK) {
  const int w = 640;
  const int h = 480;
  const Intrinsics k{530.0, 545.0, 322.3, 236.8};
  const double n = 0.05;
  const double f = 80.0;
  const Eigen::Matrix4d P = glProjection(k, w, h, n, f);
  core::Rng rng(3);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d c(rng.uniform(-2, 2), rng.uniform(-1, 1), rng.uniform(0.2, 20));
    const Eigen::Vector4d clip = P * c.homogeneous();
    EXPECT_NEAR(clip.w(), c.z(), 1e-12);
    const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
    // Window coordinates, pixel centres at +0.5; rows read back top first.
    const double u = (ndc.x() + 1.0) * 0.5 * w - 0.5;
    const double v = (ndc.y() + 1.0) * 0.5 * h - 0.5;
    EXPECT_NEAR(u, k.fx * c.x() / c.z() + k.cx, 1e-9);
    EXPECT_NEAR(v, k.fy * c.y() / c.z() + k.cy, 1e-9);
  }
  auto depthAt = [&](double z) {
    const Eigen::Vector4d clip = P * Eigen::Vector4d(0, 0, z, 1);
    return clip.z() / clip.w();
  };
  EXPECT_NEAR(depthAt(n), -1.0, 1e-12);
  EXPECT_NEAR(depthAt(f), 1.0, 1e-12);
}

}  // namespace
}  // namespace visform::render
