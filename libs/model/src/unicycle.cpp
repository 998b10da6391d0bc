#include "visform/model/unicycle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "visform/core/angles.hpp"

namespace visform::model {

namespace {

// Input that does not drive a velocity beyond its bound.
double clipAtLimit(double rate, double value, double bound) {
  if (value >= bound && rate > 0.0) return 0.0;
  if (value <= -bound && rate < 0.0) return 0.0;
  return rate;
}

UnicycleState axpy(const UnicycleState& s, double h, const UnicycleState& k) {
  return {s.x + h * k.x, s.y + h * k.y, s.theta + h * k.theta, s.v + h * k.v, s.w + h * k.w};
}

}  // namespace

bool UnicycleState::isFinite() const {
  return std::isfinite(x) && std::isfinite(y) && std::isfinite(theta) && std::isfinite(v) &&
         std::isfinite(w);
}

UnicycleState unicycleDerivative(const UnicycleState& s, double F, double T,
                                 const SpeedLimits& limits) {
  // eq 2.1: x' = v cos(theta), y' = v sin(theta), theta' = w, m v' = F, J w' = T.
  return {s.v * std::cos(s.theta), s.v * std::sin(s.theta), s.w,
          clipAtLimit(F, s.v, limits.vmax), clipAtLimit(T, s.w, limits.wmax)};
}

UnicycleState rk4Step(const UnicycleState& s, double F, double T, double dt,
                      const SpeedLimits& limits) {
  // Inputs clipped once, at the start of the step: a stage that reaches a limit
  // exactly must not switch the input off inside the step (the final clamp
  // handles any overshoot).
  const SpeedLimits open{std::numeric_limits<double>::infinity(),
                         std::numeric_limits<double>::infinity()};
  const double f = clipAtLimit(F, s.v, limits.vmax), t = clipAtLimit(T, s.w, limits.wmax);
  const UnicycleState k1 = unicycleDerivative(s, f, t, open);
  const UnicycleState k2 = unicycleDerivative(axpy(s, dt / 2, k1), f, t, open);
  const UnicycleState k3 = unicycleDerivative(axpy(s, dt / 2, k2), f, t, open);
  const UnicycleState k4 = unicycleDerivative(axpy(s, dt, k3), f, t, open);
  UnicycleState n = s;
  n.x += dt / 6 * (k1.x + 2 * k2.x + 2 * k3.x + k4.x);
  n.y += dt / 6 * (k1.y + 2 * k2.y + 2 * k3.y + k4.y);
  n.theta = core::wrapAngle(s.theta + dt / 6 * (k1.theta + 2 * k2.theta + 2 * k3.theta + k4.theta));
  n.v = std::clamp(s.v + dt / 6 * (k1.v + 2 * k2.v + 2 * k3.v + k4.v), -limits.vmax, limits.vmax);
  n.w = std::clamp(s.w + dt / 6 * (k1.w + 2 * k2.w + 2 * k3.w + k4.w), -limits.wmax, limits.wmax);
  return n;
}

}  // namespace visform::model
