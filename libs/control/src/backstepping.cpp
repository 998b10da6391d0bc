#include "visform/control/backstepping.hpp"

#include "visform/control/formation_law.hpp"

namespace visform::control {

namespace {

// Bound on the estimated omega_d' against peaking of the extended observer [rad/s^2].
constexpr double kOmegaDDotBound = 100.0;

}  // namespace

Backstepping::Backstepping(const LawConfig& cfg)
    : cfg_(cfg),
      ext_(cfg.hgo_alpha, cfg.backstep_eps, 1, kOmegaDDotBound),
      p1_(lyapunovColumn(cfg.k1)),
      p2_(lyapunovColumn(cfg.k2)) {}

double Backstepping::torque(double omega_d, double omega, const Eigen::Vector2d& e,
                            const Eigen::Vector2d& e_dot, const Eigen::Vector2d& g_star2,
                            double dt) {
  Eigen::VectorXd y(1);
  y(0) = omega_d;
  if (!started_) {
    ext_.reset(y);
    started_ = true;
  } else {
    ext_.step(dt, y);
  }
  omega_d_dot_ = ext_.derivative(1)(0);
  // r = 2 B^T P z per channel.
  const Eigen::Vector2d r(2.0 * (p1_(0) * e(0) + p1_(1) * e_dot(0)),
                          2.0 * (p2_(0) * e(1) + p2_(1) * e_dot(1)));
  return omega_d_dot_ - cfg_.kz * (omega - omega_d) + r.dot(g_star2);  // eq 5.54
}

}  // namespace visform::control
