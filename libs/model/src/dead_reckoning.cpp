#include "visform/model/dead_reckoning.hpp"

#include <cmath>

#include "visform/core/angles.hpp"

namespace visform::model {

void DeadReckoning::advance(double v, double omega, double dt) {
  if (!std::isfinite(v) || !std::isfinite(omega) || !std::isfinite(dt) || dt <= 0.0) return;
  const double th0 = pose_.theta;
  const double dth = omega * dt;
  // Below this turn per step, sin(dth)/dth = 1 - dth^2/6 is 1 to double precision.
  if (std::abs(dth) < 1e-9) {
    pose_.x += v * dt * std::cos(th0);
    pose_.y += v * dt * std::sin(th0);
  } else {
    const double r = v / omega;
    pose_.x += r * (std::sin(th0 + dth) - std::sin(th0));
    pose_.y += r * (std::cos(th0) - std::cos(th0 + dth));
  }
  pose_.theta = core::wrapAngle(th0 + dth);
}

}  // namespace visform::model
