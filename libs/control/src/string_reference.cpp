#include "visform/control/string_reference.hpp"

#include <algorithm>
#include <cmath>

#include "visform/core/angles.hpp"

namespace visform::control {

StringReference::StringReference(const StringConfig& cfg, double ell_d, double alpha_d,
                                 const estimation::HighGainObserverConfig& hgo)
    : cfg_(cfg),
      ell_d_(ell_d),
      alpha_d_(alpha_d),
      lever_(std::abs(ell_d * std::cos(alpha_d))),
      heading_obs_(hgo) {}

double StringReference::headingLag(double speed) const {
  const double a = lever_ / std::max(std::abs(speed), cfg_.v_floor);
  return std::max(cfg_.heading_lag * a, cfg_.min_lag);
}

double StringReference::turnLag(double speed) const {
  const double a = lever_ / std::max(std::abs(speed), cfg_.v_floor);
  return std::max(cfg_.turn_lag * a, cfg_.min_lag);
}

ShapedSpec StringReference::update(std::optional<double> theta_i, std::optional<double> omega_i,
                                   double v, double dt) {
  Eigen::VectorXd y(1);
  if (!started_) {
    if (!theta_i) return ShapedSpec{{ell_d_, alpha_d_}, {0.0, 0.0}, {0.0, 0.0}, 0.0, false};
    y(0) = *theta_i;
    heading_obs_.reset(y, Eigen::MatrixXd::Constant(1, heading_obs_.order() - 1, omega_i.value_or(0.0)));
    theta_bar_ = *theta_i;
    omega_bar_ = omega_i.value_or(0.0);
    v_bar_ = v;
    started_ = true;
  } else {
    heading_obs_.predict(dt);
    if (theta_i) {  // unwrapped next to the observer's own estimate
      const double prior = heading_obs_.rawEstimate()(0, 0);
      y(0) = prior + core::angleDiff(*theta_i, prior);
      heading_obs_.correct(y);
    }
  }
  const Eigen::MatrixXd est = heading_obs_.estimate();
  // The observed heading unwrapped next to the filter's.
  const double theta = theta_bar_ + core::angleDiff(est(0, 0), theta_bar_);
  const double omega = omega_i.value_or(est(0, 1));
  const double T = headingLag(v), Tw = turnLag(v);
  const double k1 = 1.0 / T + 1.0 / Tw, k2 = 1.0 / (T * Tw);
  ShapedSpec out;
  // Outputs from the filter's estimate for this period, then the step to the
  // next (forward Euler: exact on a ramp, so no lag on a steady turn; stable
  // for dt k1 < 2, far inside with dt = 10 ms and T >= min_lag).
  out.delta = theta - theta_bar_;
  const double theta_bar_dot = omega_bar_ + k1 * out.delta;
  const double delta_dot = omega - theta_bar_dot;
  out.omega_known = omega_i.has_value();
  out.s_d = {ell_d_ + cfg_.headway * (v - v_bar_), alpha_d_ - out.delta};
  // ell row: the headway's rate without the own acceleration v' (see the header).
  out.s_d_dot = {-cfg_.headway * (v - v_bar_) / cfg_.speed_memory, -delta_dot};
  out.s_d_ddot = {0.0, k2 * out.delta + k1 * delta_dot};  // thetabar''; less omega_i' if known
  theta_bar_ += dt * theta_bar_dot;
  omega_bar_ += dt * k2 * out.delta;
  v_bar_ += dt * (v - v_bar_) / cfg_.speed_memory;
  return out;
}

}  // namespace visform::control
