#pragma once
// A robot's odometry on the wire is ROS 2's nav_msgs/Odometry, so that a stock
// ROS 2 node can echo rt/robot<k>/odom (README, "Watching with ROS 2"). These
// two functions are the only place that knows which fields carry what.

#include <nav_msgs/msg/Odometry.h>

#include <cstdint>

#include "visform/core/se2.hpp"

namespace visform::dds {

using OdometryMsg = nav_msgs::msg::dds_::Odometry_;

// What the controller takes from a sample: the tick it belongs to and the
// robot's own measured rates.
struct OdometryReading {
  std::int64_t stamp_ns = 0;
  double v = 0.0;      // twist.twist.linear.x [m/s]
  double omega = 0.0;  // twist.twist.angular.z [rad/s]
};

// frame_id robot<k>/odom, child_frame_id robot<k>/base_link; the pose is
// `dead_reckoned` (z = 0, yaw as a quaternion); covariances are zero (unknown).
OdometryMsg makeOdometry(int robot, const OdometryReading& reading,
                         const core::Pose2& dead_reckoned);
OdometryReading readOdometry(const OdometryMsg& msg);
// The pose in the message: the world's dead reckoning in robot<k>/odom (its
// origin is the robot's start pose).
core::Pose2 readOdometryPose(const OdometryMsg& msg);

}  // namespace visform::dds
