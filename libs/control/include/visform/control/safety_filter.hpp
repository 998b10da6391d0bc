#pragma once
// A follower's safety layer between its formation law and its wheels: it
// changes the law's v as little as possible so that the robot keeps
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
  // Kept between the axles of any two robots [m]: the default bodies
  // (0.50 x 0.46 m boxes) touch head-on at 0.50 and side by side at 0.46;
  // 0.05 m margin. (Corner to corner, both turned 40-50 deg to the line
  // between them, they can touch up to 0.68 m: docs/safety.md.)
  double distance = 0.55;
  double gamma = 2.0;   // class-K gain of the barrier condition [1/s]
  double memory = 1.0;  // a robot out of view is kept this long at its predicted place [s]
  // Formation leaders too: each gets a camera (the world draws its frames,
  // the launcher starts its vision service) and filters its trajectory law's
  // command. Off: a leader drives blind, kept off only by the others' filters.
  bool leaders = false;
};

// A robot as the filter sees it, in the own dead-reckoned (odometry) frame.
struct Neighbour {
  int id = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // its axle [m]
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // estimated [m/s]
  bool in_view = true;  // false: predicted from memory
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

 private:
  struct Entry {
    double t_seen = 0.0;
    Eigen::Vector2d position = Eigen::Vector2d::Zero();
    Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
    bool has_velocity = false;
  };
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

class SafetyFilter {
 public:
  SafetyFilter(const SafetyConfig& cfg, const RobotLimits& limits);
  // Filters the law's command `nominal` of a robot at pose `own` (odometry
  // frame) moving at v, against `neighbours`. dt: the control period, for
  // the force that goes with a filtered v.
  SafetyOutcome filter(const Command& nominal, const core::Pose2& own, double v,
                       const std::vector<Neighbour>& neighbours, double dt) const;

 private:
  SafetyConfig cfg_;
  RobotLimits limits_;
};

// A neighbour whose bearing from the own heading is within acos of this of
// ±90° is beside: the own speed cannot change its distance (safety_filter.cpp).
inline constexpr double kBesideCosine = 1e-3;
// A command whose v is changed by less than this [m/s] is the law's own:
// the filter is inactive.
inline constexpr double kSafetyActiveTolerance = 1e-3;
// Robots farther than this from the point play no part [m]: their barrier
// condition cannot bind at the robot's speeds.
inline constexpr double kNeighbourRange = 8.0;

}  // namespace visform::control
