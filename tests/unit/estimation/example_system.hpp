#pragma once
// The example systems of thesis §3: (3.11) and (3.16), for the tests.

#include <Eigen/Core>
#include <cmath>

#include "visform/estimation/rk4.hpp"

namespace visform::estimation::test {

// eq 3.11: ẋ1 = x2, ẋ2 = x2³ + u, y = x1.
inline Eigen::VectorXd sys311(const Eigen::VectorXd& x, double u) {
  Eigen::VectorXd d(2);
  d << x(1), x(1) * x(1) * x(1) + u;
  return d;
}

// eq 3.12 (true state) / 3.13 (estimate): u = −x2³ − x1 − x2.
inline double law312(const Eigen::VectorXd& x) { return -x(1) * x(1) * x(1) - x(0) - x(1); }

// eq 3.16: ẋ1 = w1 x1 + w2 x2, ẋ2 = x2³ + u, y = 10 x1.
inline Eigen::VectorXd sys316(const Eigen::VectorXd& x, const Eigen::VectorXd& w, double u) {
  Eigen::VectorXd d(2);
  d << w(0) * x(0) + w(1) * x(1), x(1) * x(1) * x(1) + u;
  return d;
}

// The stabilising law of §3.4.1: u = −x2³ − 5 x1 − 3 x2.
inline double law316(const Eigen::VectorXd& x) {
  return -x(1) * x(1) * x(1) - 5.0 * x(0) - 3.0 * x(1);
}

// Plant step over dt with `sub` RK4 sub-steps (finer than the filters' model).
template <class XDot>
Eigen::VectorXd plantStep(const XDot& xdot, const Eigen::VectorXd& x, double dt, int sub = 10) {
  Eigen::VectorXd y = x;
  for (int i = 0; i < sub; ++i) y = rk4Step(xdot, y, dt / sub);
  return y;
}

}  // namespace visform::estimation::test
