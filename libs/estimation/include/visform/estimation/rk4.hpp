#pragma once
// Classical Runge–Kutta step, used to turn continuous models ẋ = F(x) into the
// discrete transitions x_{k+1} = f(x_k, u_k) the filters take.

#include <Eigen/Core>

namespace visform::estimation {

// One RK4 step of ẋ = xdot(x) over dt (inputs held over the step).
template <class XDot>
Eigen::VectorXd rk4Step(const XDot& xdot, const Eigen::VectorXd& x, double dt) {
  const Eigen::VectorXd k1 = xdot(x);
  const Eigen::VectorXd k2 = xdot(Eigen::VectorXd(x + 0.5 * dt * k1));
  const Eigen::VectorXd k3 = xdot(Eigen::VectorXd(x + 0.5 * dt * k2));
  const Eigen::VectorXd k4 = xdot(Eigen::VectorXd(x + dt * k3));
  return x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace visform::estimation
