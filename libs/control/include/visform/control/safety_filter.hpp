#pragma once
// A follower's safety layer between its formation law and its wheels: it
// changes the law's (v, omega) as little as possible so that the robot keeps
// at least `distance` from every robot it has seen (a control barrier
// function filter, Ames et al. 2019; derivation in safety_filter.cpp), and
// remembers robots that left its view (NeighbourMemory). It knows nothing of
// formations: the law and the filter are separate units.

#include <map>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "visform/control/follower.hpp"
#include "visform/control/law_config.hpp"
#include "visform/core/se2.hpp"

namespace visform::control {

// The scenario's `safety:` section.
struct SafetyConfig {
  bool enabled = true;
  // Kept between the axles of any two robots [m], and besides kBodyGap
  // between their bodies (boxes, which can overlap up to 0.68 m apart).
  double distance = 0.55;
  double gamma = 2.0;   // class-K gain of the barrier condition [1/s]
  double memory = 1.0;  // a robot out of view is kept this long at its predicted place [s]
  // Formation leaders too: each gets a camera (the world draws its frames,
  // the launcher starts its vision service) and filters its trajectory law's
  // command. Off: a leader drives blind, kept off only by the others' filters.
  bool leaders = false;
  // The camera's readout window (services/vision RoiConfig) holds, besides
  // the leaders, every robot seen within this distance of the camera [m]: a
  // robot close by stays in every frame, not only in the whole ones. 0: the
  // leaders only.
  double window = 2.0;
  // Blind motion (BlindSpots, docs/safety.md "Blind motion"): the law's own
  // motion where the camera does not look at most blind_speed [m/s], faster
  // only where a barrier needs it. Reverse: backward (behind is never in the
  // image); All: also forward while a follower that held its place looks far
  // off its heading (services/controller kBlindBeyond). Off by default: All
  // keeps the bench's broken-up wedge free of contacts, but a follower left
  // behind on a circle, its leader curving off to the side, cannot catch up
  // at blind speed; Reverse alone did not help the bench.
  enum class Blind { Off, Reverse, All };
  Blind blind = Blind::Off;
  double blind_speed = 0.3;
};

// A robot as the filter sees it, in the own dead-reckoned (odometry) frame.
struct Neighbour {
  int id = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // its axle [m]
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // estimated [m/s]
  // Estimated over the last frames only (safety_filter.cpp); ideal sensing:
  // the same as velocity.
  Eigen::Vector2d fast_velocity = Eigen::Vector2d::Zero();
  bool in_view = true;  // false: predicted from memory
  double heading = 0.0;  // [rad]
  // Half its body's length and width [m]: a box around the axle (the
  // scenario's `body`; the default 0.50 x 0.46 m).
  Eigen::Vector2d half_body{0.25, 0.23};
};

// Robots seen by the camera, kept in the odometry frame. A robot seen at time
// t_s stays for `memory` s, at position + velocity (t − t_s): turning away or
// an occlusion does not make it vanish. Its velocity is a smoothed finite
// difference of its sightings (robots that stand, e.g. killed, read ≈ 0).
class NeighbourMemory {
 public:
  explicit NeighbourMemory(double memory) : memory_(memory) {}
  // Robot `id` seen at time t [s] at (ell, alpha, theta) (eq 5.1-5.3, from the
  // camera d ahead of the own axle) while the own pose was `own`.
  void see(double t, const core::Pose2& own, double d, int id, double ell, double alpha,
           double theta);
  // Every robot seen within `memory` s of t, at its predicted position;
  // older ones are dropped.
  std::vector<Neighbour> at(double t);
  // The same, but a robot that stood (slower than kStandingSpeed) within
  // kKeepNear of `own` when last seen is kept however long ago that was,
  // while it is still that near: a robot too close to be identified (its
  // markers leave the image) or turned away from is not forgotten while the
  // own robot stands next to it.
  std::vector<Neighbour> at(double t, const Eigen::Vector2d& own);

 private:
  struct Entry {
    double t_seen = 0.0;
    double heading = 0.0;
    Eigen::Vector2d position = Eigen::Vector2d::Zero();
    Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
    Eigen::Vector2d fast_velocity = Eigen::Vector2d::Zero();
    bool has_velocity = false;
  };
  std::vector<Neighbour> at(double t, const std::optional<Eigen::Vector2d>& own);
  double memory_;
  std::map<int, Entry> entries_;
};

// What the filter did at one tick.
struct SafetyOutcome {
  Command command;             // the law's, or the filtered one
  bool active = false;         // the filter changed the law's command
  std::optional<int> closest;  // the nearest neighbour considered
  double min_distance = 0.0;   // its axle distance [m] (0 when none)
};

// What the robot knows of the space behind it. Seen: the law may reverse
// (ideal sensing, and the controller service, whose rear is kept by the
// filters of the robots behind). Unseen: no reversing on the law's account,
// only where a barrier needs it (safety_filter.cpp; docs/safety.md).
enum class Rear { Seen, Unseen };

// What the camera leaves unseen of the robot's own path (the controller
// service, from each frame's pan): behind always, ahead when it looks far off
// its heading. The law's own motion into it is limited to
// SafetyConfig::blind_speed. None (ideal sensing, the world's exact
// observations): nothing is unseen.
struct BlindSpots {
  bool ahead = false;
};

// One barrier condition, linear in the command: av v + aw omega >= b.
struct SafetyConstraint {
  double av = 0.0, aw = 0.0, b = 0.0;
  bool hard = false;  // never traded against the others (limits, no blind reversing)
};

// The min-norm QP of the filter in (v, omega): min (v − v0)² + rho² (omega −
// omega0)² subject to `constraints`, solved exactly by enumerating its active
// sets of at most two constraints (two unknowns: a vertex, an edge or the
// interior). If the soft constraints leave nothing, the hard ones hold and the
// largest violation of the soft ones is least. Returns (v, omega).
Eigen::Vector2d solveSafetyQp(const Eigen::Vector2d& nominal, double rho,
                              const std::vector<SafetyConstraint>& constraints);

class SafetyFilter {
 public:
  // half_body: half the own body's length and width [m].
  SafetyFilter(const SafetyConfig& cfg, const RobotLimits& limits,
               const Eigen::Vector2d& half_body = {0.25, 0.23}, Rear rear = Rear::Seen);
  // Filters the law's command `nominal` of a robot at pose `own` (odometry
  // frame) moving at (v, w), against `neighbours`. dt: the control period,
  // for the force and torque that go with a filtered (v, omega).
  // `blind`: what the camera did not show, where the law's own motion keeps
  // to cfg.blind_speed (none: no such limit).
  SafetyOutcome filter(const Command& nominal, const core::Pose2& own, double v, double w,
                       const std::vector<Neighbour>& neighbours, double dt,
                       const std::optional<BlindSpots>& blind = std::nullopt) const;
  // The speeds [m/s] the law's own motion keeps to (before any barrier
  // needs more): [v_min, v_max] from the rear and the blind spots.
  Eigen::Vector2d blindBand(const std::optional<BlindSpots>& blind) const;
  // The barrier conditions filter() enforces (the unit tests look at them).
  std::vector<SafetyConstraint> constraints(const core::Pose2& own,
                                            const std::vector<Neighbour>& neighbours) const;

 private:
  SafetyConfig cfg_;
  RobotLimits limits_;
  Eigen::Vector2d half_body_;
  Rear rear_;
};

// The signed distance from point p to a box body (centre c, heading,
// half length and width) [m]: > 0 outside, < 0 inside (the least
// penetration). `normal`: unit, from the box's nearest point toward p (the
// distance's gradient in p).
double pointBoxDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& c, double heading,
                        const Eigen::Vector2d& half, Eigen::Vector2d* normal = nullptr);

// Kept between the bodies themselves (a corner of one to the other) [m].
// 0.05: what a camera's frame or two of latency and the drive's lag let two
// robots close in beyond what the filter planned (the bench's 20 robots
// touched at 1e-4 m with 0.02).
inline constexpr double kBodyGap = 0.05;
// The axle barrier keeps this much more than safety.distance [m], for the same
// lags: the distance is what the record shows kept.
inline constexpr double kDistanceMargin = 0.01;
// The corners' barriers act this much later than the axles' (their gamma is
// this times safety.gamma): they are the last resort where the bodies' corners
// reach past `distance`.
inline constexpr double kBodyGapGammaScale = 4.0;
// A corner farther than this from the other body plays no part [m]: at the
// robots' speeds and rates its barrier cannot bind.
inline constexpr double kCornerRange = 0.6;
// A neighbour whose bearing from the own heading is within acos of this of
// ±90° is beside: the own speed cannot change its distance (safety_filter.cpp).
inline constexpr double kBesideCosine = 1e-3;
// A command whose v is changed by less than this [m/s] (omega by less than
// this over rho [rad/s]) is the law's own: the filter is inactive.
inline constexpr double kSafetyActiveTolerance = 1e-3;
// NeighbourMemory::at(t, own): a standing robot this near is not forgotten.
inline constexpr double kKeepNear = 1.0;     // [m]
inline constexpr double kStandingSpeed = 0.1;  // [m/s]
// Robots farther than this from the point play no part [m]: their barrier
// condition cannot bind at the robot's speeds.
inline constexpr double kNeighbourRange = 8.0;

}  // namespace visform::control
