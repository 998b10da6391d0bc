#pragma once
// The robot: dynamic unicycle of eq 2.1 with m = J = 1 and bounded velocities
// |v| <= vmax, |omega| <= wmax.

#include "visform/core/se2.hpp"

namespace visform::model {

struct SpeedLimits {
  double vmax = 1.6;  // [m/s]
  double wmax = 3.0;  // [rad/s]
};

// State of eq 2.1: pose (x, y, theta) and velocities (v, w).
struct UnicycleState {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;  // wrapped to (-pi, pi]
  double v = 0.0;      // linear velocity [m/s]
  double w = 0.0;      // angular velocity [rad/s]

  core::Pose2 pose() const { return {x, y, theta}; }
  bool isFinite() const;
};

// Time derivative of eq 2.1 (m = J = 1): (v cos th, v sin th, w, F, T). A
// velocity at its limit is not pushed further (F or T clipped to zero), so the
// saturated plant is what RK4 integrates. The returned theta is a rate, not wrapped.
UnicycleState unicycleDerivative(const UnicycleState& s, double F, double T,
                                 const SpeedLimits& limits);

// One classical RK4 step of length dt with F and T held (each set to zero if
// the step starts at that velocity's limit pushing outward); v and w are then
// clamped to their limits and theta wrapped.
UnicycleState rk4Step(const UnicycleState& s, double F, double T, double dt,
                      const SpeedLimits& limits);

}  // namespace visform::model
