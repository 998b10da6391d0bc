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
  // Kept between the axles of any two robots [m], and besides kBodyGap
  // between their bodies (boxes, which can overlap up to 0.68 m apart).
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

 private:
  struct Entry {
    double t_seen = 0.0;
    double heading = 0.0;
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
  // half_body: half the own body's length and width [m].
  SafetyFilter(const SafetyConfig& cfg, const RobotLimits& limits,
               const Eigen::Vector2d& half_body = {0.25, 0.23});
  // Filters the law's command `nominal` of a robot at pose `own` (odometry
  // frame) moving at v, against `neighbours`. dt: the control period, for
  // the force that goes with a filtered v.
  SafetyOutcome filter(const Command& nominal, const core::Pose2& own, double v,
                       const std::vector<Neighbour>& neighbours, double dt) const;

 private:
  SafetyConfig cfg_;
  RobotLimits limits_;
  Eigen::Vector2d half_body_;
};

// The gap between two box bodies (centres c1, c2, headings, half length and
// width) along the separating axis that separates them most (the four box
// axes; the separating axis theorem): > 0 apart, <= 0 overlapping. `axis`:
// that axis, unit, pointing from body 2 to body 1.
double bodyGap(const Eigen::Vector2d& c1, double heading1, const Eigen::Vector2d& half1,
               const Eigen::Vector2d& c2, double heading2, const Eigen::Vector2d& half2,
               Eigen::Vector2d* axis = nullptr);

// Kept between the bodies themselves along their best separating axis [m].
inline constexpr double kBodyGap = 0.02;
// The body gap's barrier acts this much later than the axles' (its gamma is
// this times safety.gamma): it is the last resort where the bodies' corners
// reach past `distance`.
inline constexpr double kBodyGapGammaScale = 4.0;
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
