#pragma once
// A robot's rigid body and drive, as the world simulates it (§2.1, eq 2.1).

#include "visform/control/law_config.hpp"

namespace visform::world {

struct BodyConfig {
  // Box hull [m]; the pose (x, y) is the axle midpoint, the box centre sits
  // `hull_offset` ahead of it (negative: behind, e.g. the marker octagon).
  double length = 0.30;
  double width = 0.25;
  double height = 0.20;
  double hull_offset = 0.0;
  double mass = 1.0;     // m of eq 2.1 [kg]
  double inertia = 1.0;  // J of eq 2.1 [kg m^2]
  // Velocity tracking of the drive (eq 2.1 closed by a P loop):
  // F = m k_v (v_cmd − v), T = J k_w (w_cmd − w), then |F| ≤ Fmax, |T| ≤ Tmax.
  // With k = 1 / (control period) a command v_cmd = v + F dt — what the laws
  // of libs/control send for a force F — makes the body accelerate with F.
  double k_v = 100.0;           // [1/s]
  double k_w = 100.0;           // [1/s]
  control::RobotLimits limits;  // vmax, wmax, Fmax, Tmax (d is the camera's, unused here)
};

}  // namespace visform::world
