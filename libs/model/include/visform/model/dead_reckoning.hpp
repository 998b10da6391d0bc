#pragma once
// Wheel-odometry dead reckoning: the pose a robot would believe from its own
// measured (v, omega) alone, integrated from its start. The world publishes it
// in nav_msgs/Odometry's pose (frame robot<k>/odom) for ROS 2 tools and for a
// controller restarted mid-run (the thesis' laws need only v and omega; the
// controller dead-reckons itself from its first tick on).

#include "visform/core/se2.hpp"

namespace visform::model {

class DeadReckoning {
 public:
  explicit DeadReckoning(const core::Pose2& start = {}) : pose_(start) {}
  // Advances by dt with (v, omega) held: the exact arc of the unicycle (a
  // straight segment when omega is ~0), so the error is only the rates' noise.
  void advance(double v, double omega, double dt);
  const core::Pose2& pose() const { return pose_; }

 private:
  core::Pose2 pose_;
};

}  // namespace visform::model
