#pragma once
// Feasibility of a scenario's specs before it runs: the speed and turn rate
// each follower's spec demands while its leader drives its trajectory
// (circle radius, waypoint corners, profile), through the chain.
//
// The formation leader is simulated as visform-sim runs it (its trajectory
// law on the dynamic unicycle of eq 2.1). At each control period the
// formation is then placed as a rigid body turning with the leader's current
// (v, omega) about the instantaneous centre C = P_1 + (v / omega) n(theta_1)
// (a translation for omega = 0): each follower's camera point c on its spec
// relative to its leaders' places (eq 5.1, 5.2: P_i − c = ell (cos(theta_i +
// alpha), sin(theta_i + alpha)); for 2lf the intersection of |P_i − c| =
// ell_ik, |P_j − c| = ell_jk on the side of the designed shape, then by
// continuity), its axle a on the circle about C that the camera, d ahead of
// it, allows (the axle's velocity omega J (a − C) is along its heading h, and
// c = a + d h: |a − C|^2 = |c − C|^2 − d^2), its heading the one nearer its
// leader's. It then needs v = omega |a − C| (negative if it must back up)
// and the leader's omega; its followers are placed from its place and
// heading, so offsets add up along a chain (the rear of a wide wedge on the
// outside of a turn needs the most).
//
// This is quasi-static: what holding the spec exactly demands if the leader
// kept its current (v, omega). A demand above vmax, or above the law's turn
// bound min(wmax, law.omega_max), is a violation: the law saturates there and
// the formation breaks. How fast the leader changes (v, omega) adds a
// transient the check leaves out; the string-stable law (law.string) follows
// such changes smoothed, and demands less than the rigid spec.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "visform/scenario/scenario.hpp"

namespace visform::scenario {

enum class DemandKind { Speed, TurnRate };

struct Violation {
  int robot = 0;
  DemandKind kind = DemandKind::Speed;
  double need = 0.0;   // |v| [m/s] or |omega| [rad/s] at the worst sample
  double limit = 0.0;  // vmax, or min(wmax, law.omega_max)
  double t = 0.0;      // [s]
  Eigen::Vector2d at = Eigen::Vector2d::Zero();  // the robot's demanded position then
  std::string where;   // "at the corner near (8, 0)", "on the circle of radius 4.2 m", ...
  std::string limit_name;  // "vmax", "wmax", "law.omega_max"
};

struct RobotDemand {
  int robot = 0;
  double max_v = 0.0, max_w = 0.0;  // largest |v|, |omega| the spec demands
  double vmax = 0.0, wbound = 0.0;
};

struct Feasibility {
  std::vector<RobotDemand> robots;    // every robot, leaders first
  std::vector<Violation> violations;  // the worst sample per robot and kind
  bool ok() const { return violations.empty(); }
};

// Over the scenario's duration, at its control period.
Feasibility checkFeasibility(const Scenario& sc);

// "robot 4 needs 1.85 m/s at the corner near (8, 0); vmax 1.6"
std::string message(const Violation& v);

}  // namespace visform::scenario
