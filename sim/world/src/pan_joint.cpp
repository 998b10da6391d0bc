#include "visform/world/pan_joint.hpp"

#include <algorithm>
#include <cmath>

namespace visform::world {

void PanJoint::setCommand(double target) {
  if (std::isfinite(target)) command = std::clamp(target, -limit, limit);
}

void PanJoint::step(double dt) {
  const double max_move = rate * dt;
  angle += std::clamp(command - angle, -max_move, max_move);
}

}  // namespace visform::world
