#include "visform/vision/observation.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "visform/core/angles.hpp"
#include "visform/vision/so3.hpp"

namespace visform::vision {

RigidPose cameraInRobot(const CameraModel& camera, double pan) {
  // OpenCV camera axes in a robot-style frame: z (forward) -> x, x (right) -> -y, y (down) -> -z.
  Eigen::Matrix3d C;
  C << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  RigidPose p;
  p.R = Eigen::AngleAxisd(pan, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
        Eigen::AngleAxisd(camera.tilt, Eigen::Vector3d::UnitY()).toRotationMatrix() * C;
  p.t = Eigen::Vector3d(camera.d, 0.0, camera.height);
  return p;
}

FormationVariables formationVariables(const RigidPose& leaderInCamera, const CameraModel& camera,
                                      double pan) {
  FormationVariables v;
  v.pc = leaderInCamera.t;
  const RigidPose cr = cameraInRobot(camera, pan);
  // Leader axle centre and heading in the follower's robot frame.
  const Eigen::Vector3d pi = cr.R * leaderInCamera.t + cr.t;
  const Eigen::Vector3d xi = cr.R * leaderInCamera.R.col(0);
  const double dx = pi.x() - camera.d, dy = pi.y();
  v.ell = std::hypot(dx, dy);                             // eq 4.1 / 5.1 (planar)
  v.theta = core::wrapAngle(std::atan2(xi.y(), xi.x()));  // theta_i - theta_k
  const double bearing = std::atan2(dy, dx);              // zeta - theta_k
  v.alpha = core::wrapAngle(bearing - v.theta);           // zeta - theta_i
  v.theta_t = core::wrapAngle(bearing - pan);  // eq 4.2 (= atan2(-x_c, z_c) for a level camera)
  v.theta_m =
      core::wrapAngle(v.theta - pan);  // so alpha = theta_t - theta_m, theta = theta_p + theta_m
  return v;
}

namespace {

// What speaks for an observation being right, strongest first.
struct Support {
  int faces = 0;
  int hamming = 0;       // summed over the faces
  double quality = 1.0;  // smallest read margin
  bool operator<(const Support& o) const {
    if (faces != o.faces) return faces < o.faces;
    if (hamming != o.hamming) return hamming > o.hamming;
    return quality < o.quality;
  }
};

}  // namespace

RobotObserver::RobotObserver(const markers::OctagonGeometry& geometry, const ObserverConfig& config)
    : geometry_(geometry), config_(config) {}

std::vector<RobotObservation> RobotObserver::observe(const Detections& detections,
                                                     const CameraModel& camera, double pan) {
  ++frame_;
  implausible_.clear();
  std::vector<RobotObservation> out;
  std::vector<Support> support;
  // Group by robot; a face seen twice keeps its best-quality read.
  std::map<int, std::map<int, const Detection*>> byRobot;
  for (const Detection& d : detections.markers) {
    if (!geometry_.hasFace(d.face)) continue;
    const Detection*& slot = byRobot[d.robot][d.face];
    if (!slot || d.quality > slot->quality) slot = &d;
  }
  for (const auto& [robot, faces] : byRobot) {
    std::vector<Eigen::Vector3d> p3;
    std::vector<Eigen::Vector2d> p2;
    RobotObservation obs;
    obs.robot = robot;
    Support sup;
    for (const auto& [face, det] : faces) {
      ++sup.faces;
      sup.hamming += det->hamming;
      sup.quality = std::min(sup.quality, det->quality);
      const auto corners = markers::markerCorners(config_.family, geometry_, face);
      for (int i = 0; i < 4; ++i) {
        p3.push_back(corners[i]);
        p2.emplace_back(det->corners[i].x, det->corners[i].y);
      }
      obs.faces.push_back(face);
    }
    std::optional<RigidPose> seed;
    const auto prev = previous_.find(robot);
    if (config_.method != PoseMethod::Posit && prev != previous_.end() &&
        frame_ - prev->second.frame <= config_.seed_frames) {
      seed = prev->second.pose;
    }
    obs.pose = estimatePose(p3, p2, camera.K, config_.method, seed, config_.pose);
    if (!obs.pose.valid || obs.pose.reproj_rms > config_.max_reproj_rms) continue;
    obs.reproj_rms = obs.pose.reproj_rms;
    obs.vars = formationVariables(obs.pose.pose, camera, pan);
    // Covariance of (ell, alpha, theta): numerical Jacobian of the formation
    // variables in the pose parameters (w, t) of PoseResult::covariance.
    Eigen::Matrix<double, 3, 6> G;
    Eigen::Matrix<double, 6, 1> th;
    th << logMap(obs.pose.pose.R), obs.pose.pose.t;
    for (int k = 0; k < 6; ++k) {
      const double h = k < 3 ? 1e-6 : 1e-6 * std::max(1.0, obs.pose.pose.t.norm());
      Eigen::Matrix<double, 6, 1> a = th, b = th;
      a(k) += h;
      b(k) -= h;
      const auto fa = formationVariables({expMap(a.head<3>()), a.tail<3>()}, camera, pan);
      const auto fb = formationVariables({expMap(b.head<3>()), b.tail<3>()}, camera, pan);
      G(0, k) = (fa.ell - fb.ell) / (2 * h);
      G(1, k) = core::angleDiff(fa.alpha, fb.alpha) / (2 * h);
      G(2, k) = core::angleDiff(fa.theta, fb.theta) / (2 * h);
    }
    obs.covariance = G * obs.pose.covariance * G.transpose();
    out.push_back(std::move(obs));
    support.push_back(sup);
  }

  // Solid robots do not interpenetrate: of two observations whose octagon
  // axes are closer than the bodies allow, the less supported one is a
  // misread (e.g. a quad spliced from faces of two robots).
  if (config_.separation_tolerance >= 0.0 && out.size() > 1) {
    const double minDist = 2.0 * geometry_.apothem - config_.separation_tolerance;
    const RigidPose cr = cameraInRobot(camera, pan);
    std::vector<Eigen::Vector2d> axis;
    for (const auto& o : out) {
      const Eigen::Vector3d a =
          o.pose.pose.R * Eigen::Vector3d(geometry_.centre_x, 0.0, 0.0) + o.pose.pose.t;
      axis.push_back((cr.R * a + cr.t).head<2>());
    }
    std::vector<bool> drop(out.size(), false);
    // Strongest first, so a misread never removes a well-supported robot.
    std::vector<std::size_t> order(out.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return support[b] < support[a]; });
    for (std::size_t oi = 0; oi < order.size(); ++oi) {
      const std::size_t i = order[oi];
      for (std::size_t oj = 0; oj < oi && !drop[i]; ++oj) {
        const std::size_t j = order[oj];
        if (!drop[j] && (axis[i] - axis[j]).norm() < minDist) drop[i] = true;
      }
    }
    std::vector<RobotObservation> kept;
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (drop[i]) {
        implausible_.push_back(out[i].robot);
      } else {
        kept.push_back(std::move(out[i]));
      }
    }
    out = std::move(kept);
  }
  for (const auto& o : out) previous_[o.robot] = Track{o.pose.pose, frame_};
  return out;
}

}  // namespace visform::vision
