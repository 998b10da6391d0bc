#pragma once
// Formation leader laws (in-degree 0, §2.3): a reference velocity profile the
// leader tracks through its own dynamics. The leader knows only its odometry
// and, for waypoints, its dead-reckoned pose.

#include <array>
#include <memory>
#include <vector>

#include "visform/control/follower.hpp"
#include "visform/core/se2.hpp"

namespace visform::control {

enum class TrajectoryKind { Line, Circle, Waypoints, Profile };

struct TrajectoryConfig {
  TrajectoryKind kind = TrajectoryKind::Line;
  double v = 1.0;  // line/circle: linear speed [m/s]; waypoints: cruise speed
  double w = 0.0;  // circle: angular speed [rad/s]
  std::vector<std::array<double, 2>> waypoints;  // (x, y) [m], visited in order
  double waypoint_radius = 0.2;                  // a waypoint is reached within this [m]
  double heading_gain = 2.0;                     // waypoints: omega = gain * heading error
  std::vector<std::array<double, 3>> profile;    // (t, v, w): piecewise linear in t ("evader")
  double accel_gain = 10.0;                      // F = accel_gain (v_ref − v) + v̇_ref
};

// Reference (v, w) and its derivative at time t for time-parametrised kinds.
struct Reference {
  double v = 0.0, w = 0.0, dv = 0.0, dw = 0.0;
};

class LeaderController {
 public:
  explicit LeaderController(TrajectoryConfig cfg, RobotLimits limits);
  // pose: the leader's own pose estimate (waypoints only); v, w: odometry.
  Command step(double t, const core::Pose2& pose, double v, double w, double dt);
  Reference reference(double t, const core::Pose2& pose) const;
  // A leader restarted mid-run at `pose` (it started at `start`): waypoints go
  // on with the leg nearest to it (start→w0, w0→w1, ...), not from w0 again.
  // A path that passes close to an earlier leg may resume on that one.
  void resumeAt(const core::Pose2& start, const core::Pose2& pose);

 private:
  TrajectoryConfig cfg_;
  RobotLimits limits_;
  std::size_t next_waypoint_ = 0;
  bool finished_ = false;
};

}  // namespace visform::control
