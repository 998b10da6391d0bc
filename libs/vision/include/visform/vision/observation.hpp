#pragma once
// From detections to what the controller needs (§4.1 step 5, eq 4.1–4.4):
// the joint pose of each seen robot from all its visible faces, then the
// formation variables ell, theta_t, alpha, theta of the control chapter.
//
// Definitions (must match eq 5.1–5.3): leader i at (x_i, y_i, theta_i),
// follower k at (x_k, y_k, theta_k) with its camera at
// p_c = (x_k + d cos theta_k, y_k + d sin theta_k):
//   ell   = |p_i - p_c|                 (p_i = leader axle centre, planar)
//   zeta  = atan2(y_i - y_c, x_i - x_c)
//   alpha = wrap(zeta - theta_i),  theta = wrap(theta_i - theta_k).
// In the camera's panned frame: theta_t = atan2(-x_c, z_c) (eq 4.2, bearing),
// theta_m the leader's heading relative to the camera's axis, so that
// alpha = theta_t - theta_m (eq 4.3) and theta = theta_p + theta_m (eq 4.4).

#include <Eigen/Core>
#include <map>
#include <optional>
#include <vector>

#include "visform/markers/family.hpp"
#include "visform/markers/octagon_geometry.hpp"
#include "visform/vision/detector.hpp"
#include "visform/vision/pose.hpp"

namespace visform::vision {

// The follower's camera: intrinsics and mount (§2.1), same meaning as
// render::CameraMount (d ahead of the axle, height above the floor, tilt
// positive looking down, on a pan joint that turns left for positive pan).
struct CameraModel {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  double d = 0.0;
  double height = 0.28;
  double tilt = 0.0;
};

struct FormationVariables {
  Eigen::Vector3d pc =
      Eigen::Vector3d::Zero();  // (x_c, y_c, z_c): leader origin in the camera frame
  double theta_m = 0.0;          // leader heading relative to the camera axis (eq 4.3–4.4)
  double theta_t = 0.0;          // bearing in the camera's panned frame (eq 4.2)
  double ell = 0.0;             // eq 4.1 (planar, per eq 5.1)
  double alpha = 0.0;           // eq 4.3
  double theta = 0.0;           // eq 4.4
};

// The formation variables of a leader whose robot frame maps into the
// camera frame by `leaderInCamera` (X_c = R X_leader + t), for pan theta_p.
FormationVariables formationVariables(const RigidPose& leaderInCamera, const CameraModel& camera,
                                      double pan);

// Camera frame -> follower robot frame (x forward, y left, z up).
RigidPose cameraInRobot(const CameraModel& camera, double pan);

struct RobotObservation {
  int robot = 0;
  FormationVariables vars;
  // Covariance of (ell, alpha, theta) propagated from the pose fit.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  std::vector<int> faces;  // octagon sides used
  double reproj_rms = 0.0;  // px
  PoseResult pose;         // the leader's robot frame in the camera frame
};

struct ObserverConfig {
  PoseMethod method = PoseMethod::Lowe;
  // Lowe starts from the previous frame's pose of the same robot when it was
  // seen within this many frames (0 = always start from POSIT).
  int seed_frames = 1;
  // Observations whose reprojection error exceeds this are dropped (px).
  double max_reproj_rms = 3.0;
  PoseOptions pose{};
  // Marker family whose corners the detections carry (markers::markerCorners):
  // Visform codes fill the face, AprilTag/ArUco squares sit centred on it.
  markers::Family family = markers::Family::Visform;
  // Physical plausibility: robots are solid, so two octagon axes are never
  // closer than 2 * apothem (each octagon holds its inscribed circle). Two
  // observations closer than 2 * apothem - separation_tolerance cannot both be
  // right; the one with less support (fewer faces, then larger Hamming
  // distance, then lower read quality) is dropped. The tolerance is far
  // above the pose error (p95 range error 0.5 %, 2.5 cm at 5 m). A negative
  // value turns the check off.
  double separation_tolerance = 0.22;  // m
};

// Joint pose per robot from all of its faces in one frame (non-coplanar
// points across faces remove the planar flip). Keeps the last pose of each
// robot to seed the next frame's Lowe iteration.
class RobotObserver {
 public:
  RobotObserver(const markers::OctagonGeometry& geometry, const ObserverConfig& config = {});

  std::vector<RobotObservation> observe(const Detections& detections, const CameraModel& camera,
                                        double pan);

  // Robots of the last observe() dropped as physically impossible (a body
  // inside a better-supported robot's body): misreads, for diagnostics.
  const std::vector<int>& lastImplausible() const { return implausible_; }

  void reset() { previous_.clear(); }

 private:
  struct Track {
    RigidPose pose;
    long frame = 0;
  };
  markers::OctagonGeometry geometry_;
  ObserverConfig config_;
  std::map<int, Track> previous_;
  std::vector<int> implausible_;
  long frame_ = 0;
};

}  // namespace visform::vision
