#include "visform/core/angles.hpp"

#include <cmath>

namespace visform::core {

double wrapAngle(double a) {
  if (!std::isfinite(a)) return a;  // NaN/inf propagate; callers check finiteness.
  double r = std::fmod(a + kPi, 2.0 * kPi);  // (-2pi, 2pi)
  if (r <= 0.0) r += 2.0 * kPi;              // (0, 2pi]
  return r - kPi;                            // (-pi, pi]
}

}  // namespace visform::core
