#pragma once
// Bullet rigid-body physics of a robot team on a ground plane (design card,
// "World"): unicycles with ideal wheels (no lateral slip in free motion),
// velocity commands tracked through the dynamic model of eq 2.1, and
// robot–robot collisions from Bullet's contact manifolds. Pure: no DDS, no
// clock; the same calls give bit-identical states.

#include <memory>
#include <vector>

#include "visform/core/se2.hpp"
#include "visform/world/body_config.hpp"

namespace visform::world {

struct PhysicsConfig {
  double dt = 1e-3;       // physics step [s] (1 kHz)
  double gravity = 9.81;  // [m/s^2]
  // Largest lateral acceleration the wheels can resist [m/s^2]; the ideal
  // wheel of §2.1 (default) resists any. Collisions push only past this.
  double lateral_grip = 1e9;
  double restitution = 0.1;     // robot–robot
  double robot_friction = 0.5;  // robot–robot
};

struct BodyState {
  core::Pose2 pose;        // axle midpoint and heading
  double v = 0.0;          // forward speed along the heading [m/s]
  double w = 0.0;          // yaw rate [rad/s]
  double v_lateral = 0.0;  // sideways speed (0 for ideal wheels in free motion)
};

struct Contact {
  int a = 0, b = 0;         // robot indices, a < b
  double depth = 0.0;       // deepest penetration [m] (> 0)
  double x = 0.0, y = 0.0;  // contact point on the ground plane [m]
};

class Physics {
 public:
  explicit Physics(PhysicsConfig cfg = {});
  ~Physics();
  Physics(const Physics&) = delete;
  Physics& operator=(const Physics&) = delete;

  // Adds a robot at `pose` moving forward at v0; returns its index (0, 1, ...
  // in call order). Its command starts at (v0, 0).
  int addRobot(const BodyConfig& body, const core::Pose2& pose, double v0 = 0.0);
  // The (v, w) the drive tracks from now on; clamped to the robot's vmax, wmax.
  void setCommand(int robot, double v_cmd, double w_cmd);
  // Advances one physics step of cfg.dt.
  void step();

  BodyState state(int robot) const;
  // Robot–robot contacts touching after the last step, sorted by (a, b).
  const std::vector<Contact>& contacts() const;
  int size() const;
  double time() const;  // steps × dt [s]
  const PhysicsConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace visform::world
