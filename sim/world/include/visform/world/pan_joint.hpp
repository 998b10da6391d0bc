#pragma once
// The camera's pan joint theta_p (§2.1, Fig. 2.2): tracks a commanded angle
// with a rate limit.

namespace visform::world {

struct PanJoint {
  double angle = 0.0;    // theta_p [rad], relative to the robot's heading
  double command = 0.0;  // the angle being tracked [rad]
  double rate = 3.0;     // |dtheta_p/dt| limit [rad/s]
  double limit = 3.0;    // |theta_p| ≤ limit [rad] (cable stops)

  void setCommand(double target);  // non-finite targets are ignored
  void step(double dt);            // moves toward the command by at most rate·dt
};

}  // namespace visform::world
