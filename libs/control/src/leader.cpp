#include "visform/control/leader.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "visform/core/angles.hpp"

namespace visform::control {

LeaderController::LeaderController(TrajectoryConfig cfg, RobotLimits limits)
    : cfg_(std::move(cfg)), limits_(limits) {}

Reference LeaderController::reference(double t, const core::Pose2& pose) const {
  Reference r;
  switch (cfg_.kind) {
    case TrajectoryKind::Line:
      r.v = cfg_.v;
      break;
    case TrajectoryKind::Circle:
      r.v = cfg_.v;
      r.w = cfg_.w;
      break;
    case TrajectoryKind::Waypoints: {
      if (finished_ || next_waypoint_ >= cfg_.waypoints.size()) break;  // stop at the end
      const auto& wp = cfg_.waypoints[next_waypoint_];
      const double bearing = std::atan2(wp[1] - pose.y, wp[0] - pose.x);
      const double err = core::angleDiff(bearing, pose.theta);
      // Slow down while turning hard so the followers can keep up.
      r.v = cfg_.v * std::max(0.0, std::cos(err));
      r.w = cfg_.heading_gain * err;
      break;
    }
    case TrajectoryKind::Profile: {
      const auto& p = cfg_.profile;
      if (p.empty()) break;
      if (t <= p.front()[0]) {
        r.v = p.front()[1];
        r.w = p.front()[2];
      } else if (t >= p.back()[0]) {
        r.v = p.back()[1];
        r.w = p.back()[2];
      } else {
        const auto it = std::upper_bound(p.begin(), p.end(), t,
                                         [](double x, const auto& row) { return x < row[0]; });
        const auto& b = *it;
        const auto& a = *(it - 1);
        const double span = b[0] - a[0];
        const double s = span > 0 ? (t - a[0]) / span : 1.0;
        r.v = a[1] + s * (b[1] - a[1]);
        r.w = a[2] + s * (b[2] - a[2]);
        if (span > 0) {
          r.dv = (b[1] - a[1]) / span;
          r.dw = (b[2] - a[2]) / span;
        }
      }
      break;
    }
  }
  return r;
}

void LeaderController::resumeAt(const core::Pose2& start, const core::Pose2& pose) {
  if (cfg_.kind != TrajectoryKind::Waypoints || cfg_.waypoints.empty()) return;
  const Eigen::Vector2d p = pose.position();
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector2d a = start.position();
  for (std::size_t i = 0; i < cfg_.waypoints.size(); ++i) {
    const Eigen::Vector2d b(cfg_.waypoints[i][0], cfg_.waypoints[i][1]);
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double s = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double dist = (a + s * ab - p).norm();
    if (dist < best) {
      best = dist;
      next_waypoint_ = i;
    }
    a = b;
  }
  finished_ = false;
}

Command LeaderController::step(double t, const core::Pose2& pose, double v, double w, double dt) {
  if (cfg_.kind == TrajectoryKind::Waypoints && next_waypoint_ < cfg_.waypoints.size()) {
    const auto& wp = cfg_.waypoints[next_waypoint_];
    if (std::hypot(wp[0] - pose.x, wp[1] - pose.y) < cfg_.waypoint_radius) ++next_waypoint_;
    if (next_waypoint_ >= cfg_.waypoints.size()) finished_ = true;
  }
  Command c;
  if (!std::isfinite(v) || !std::isfinite(w) || !pose.isFinite() || !(dt > 0)) {
    c.status = CommandStatus::NonFiniteBraking;
    c.F = std::clamp(-cfg_.accel_gain * (std::isfinite(v) ? v : 0.0), -limits_.Fmax, limits_.Fmax);
    return c;
  }
  const Reference r = reference(t, pose);
  const double vref = std::clamp(r.v, -limits_.vmax, limits_.vmax);
  const double wref = std::clamp(r.w, -limits_.wmax, limits_.wmax);
  // Velocity tracking through the dynamic model (eq 2.1, m = J = 1).
  c.F = std::clamp(cfg_.accel_gain * (vref - v) + r.dv, -limits_.Fmax, limits_.Fmax);
  c.T = std::clamp(cfg_.accel_gain * (wref - w) + r.dw, -limits_.Tmax, limits_.Tmax);
  c.v = std::clamp(v + c.F * dt, -limits_.vmax, limits_.vmax);
  c.w = std::clamp(w + c.T * dt, -limits_.wmax, limits_.wmax);
  if (finished_) c.status = CommandStatus::WaypointsDone;
  return c;
}

}  // namespace visform::control
