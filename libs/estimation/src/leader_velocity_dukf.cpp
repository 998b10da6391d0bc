#include "visform/estimation/leader_velocity_dukf.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <utility>

#include "visform/core/angles.hpp"
#include "visform/core/error.hpp"
#include "visform/estimation/rk4.hpp"
#include "visform/model/first_order.hpp"

namespace visform::estimation {

Eigen::Vector3d leaderFollowerRates(const Eigen::Vector3d& x, const Eigen::Vector2d& follower_u,
                                    const Eigen::Vector2d& leader_u, double d) {
  // eq 4.56 is eq 5.6 (libs/model) in the state (ℓ, α, β): β' = α' + θ'.
  model::LeaderFollowerState s;
  s.ell = x(0);
  s.alpha = x(1);
  s.beta = x(2);
  s.theta = x(2) - x(1);
  const model::PolarRates r = model::polarRates(s, follower_u, leader_u, d);
  return {r.ell_dot, r.alpha_dot, r.alpha_dot + r.theta_dot};
}

DualUkfModel leaderFollowerDualModel(double d, const Eigen::Vector3d& n_bias, double max_substep,
                                     double ell_min) {
  DualUkfModel m;
  m.f = [d, max_substep, ell_min](const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                                  const Eigen::VectorXd& w) {
    const double dt = u(2);
    const int sub = std::max(1, static_cast<int>(std::ceil(dt / max_substep - 1e-9)));
    const Eigen::Vector2d fu(u(0), u(1)), lu(w(0), w(1));
    const auto rates = [&](const Eigen::VectorXd& s) -> Eigen::VectorXd {
      Eigen::Vector3d sc = s;
      sc(0) = std::max(sc(0), ell_min);
      return leaderFollowerRates(sc, fu, lu, d);
    };
    Eigen::VectorXd s = x;
    for (int i = 0; i < sub; ++i) s = rk4Step(rates, s, dt / sub);
    s(0) = std::max(s(0), ell_min);
    return s;
  };
  m.h = [n_bias](const Eigen::VectorXd& x, const Eigen::VectorXd&, const Eigen::VectorXd&) {
    Eigen::VectorXd y(3);
    y << x(0), x(1), x(2) - x(1);  // (ℓ, α, θ = β − α)
    return Eigen::VectorXd(y + n_bias);
  };
  const ResidualFn wrap12 = [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    Eigen::VectorXd r = a - b;
    r(1) = core::wrapAngle(r(1));
    r(2) = core::wrapAngle(r(2));
    return r;
  };
  m.x_residual = wrap12;
  m.y_residual = wrap12;
  m.x_normalize = [](const Eigen::VectorXd& x) {
    Eigen::VectorXd s = x;
    s(1) = core::wrapAngle(s(1));
    s(2) = core::wrapAngle(s(2));
    return s;
  };
  return m;
}

UkfModel leaderFollowerJointModel(double d, const Eigen::Vector3d& n_bias, double max_substep,
                                  double ell_min) {
  const DualUkfModel dm = leaderFollowerDualModel(d, n_bias, max_substep, ell_min);
  UkfModel m;
  const DualFn f = dm.f, h = dm.h;
  m.f = [f](const Eigen::VectorXd& xa, const Eigen::VectorXd& u) {
    Eigen::VectorXd next = xa;
    next.head(3) = f(xa.head(3), u, xa.tail(2));
    return next;
  };
  m.h = [h](const Eigen::VectorXd& xa, const Eigen::VectorXd& u) {
    return h(xa.head(3), u, xa.tail(2));
  };
  const ResidualFn r3 = dm.x_residual;
  m.x_residual = [r3](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    Eigen::VectorXd r = a - b;
    r.head(3) = r3(a.head(3), b.head(3));
    return r;
  };
  m.y_residual = dm.y_residual;
  const NormalizeFn n3 = dm.x_normalize;
  m.x_normalize = [n3](const Eigen::VectorXd& xa) {
    Eigen::VectorXd s = xa;
    s.head(3) = n3(xa.head(3));
    return s;
  };
  return m;
}

LeaderVelocityDukf::LeaderVelocityDukf(LeaderVelocityDukfConfig cfg) : cfg_(std::move(cfg)) {
  if (!(cfg_.max_substep > 0.0))
    throw core::InputError("LeaderVelocityDukf: max_substep must be > 0");
  if (!(cfg_.max_gap > 0.0)) throw core::InputError("LeaderVelocityDukf: max_gap must be > 0");
  if (!(cfg_.forgetting > 0.0 && cfg_.forgetting <= 1.0))
    throw core::InputError("LeaderVelocityDukf: forgetting must be in (0, 1]");
}

void LeaderVelocityDukf::reset() {
  dukf_.reset();
  joint_.reset();
  est_ = LeaderVelocityEstimate{};
}

Eigen::VectorXd LeaderVelocityDukf::input(double dt, double v_own, double w_own) const {
  Eigen::VectorXd u(3);
  u << v_own, w_own, dt;
  return u;
}

void LeaderVelocityDukf::start(const Eigen::Vector3d& x0, const Eigen::Matrix3d& Px0) {
  if (cfg_.mode == LeaderFilterMode::Dual) {
    DualUkfConfig dc;
    dc.Rv_x = Eigen::MatrixXd::Zero(3, 3);
    dc.parameter_noise_includes_state = cfg_.parameter_noise_includes_state;
    dc.Rn = cfg_.Rn;
    dc.parameter.forgetting = cfg_.forgetting;
    dc.parameter.Rv = Eigen::MatrixXd::Zero(2, 2);
    dc.parameter.max_variance = cfg_.max_parameter_variance;
    dc.parameter.ut = cfg_.ut;
    dc.ut = cfg_.ut;
    if (cfg_.injection_cov) dc.injection_cov = *cfg_.injection_cov;
    dc.injection_seed = cfg_.injection_seed;
    dukf_.emplace(leaderFollowerDualModel(cfg_.d, cfg_.n_bias, cfg_.max_substep, cfg_.ell_min), x0,
                  Eigen::MatrixXd(Px0), Eigen::VectorXd(cfg_.w0), Eigen::MatrixXd(cfg_.Pw0), dc);
  } else {
    Eigen::VectorXd xa(5);
    xa << x0, cfg_.w0;
    Eigen::MatrixXd pa = Eigen::MatrixXd::Zero(5, 5);
    pa.topLeftCorner(3, 3) = Px0;
    pa.bottomRightCorner(2, 2) = cfg_.Pw0;
    joint_.emplace(leaderFollowerJointModel(cfg_.d, cfg_.n_bias, cfg_.max_substep, cfg_.ell_min),
                   xa, pa, Eigen::MatrixXd::Zero(5, 5), Eigen::MatrixXd(cfg_.Rn), cfg_.ut);
  }
}

void LeaderVelocityDukf::advance(double dt, double v_own, double w_own, const Eigen::Vector3d* y) {
  const Eigen::VectorXd u = input(dt, v_own, w_own);
  if (dukf_) {
    dukf_->setNoise(cfg_.Qx * dt, cfg_.Qw * dt);
    if (y)
      dukf_->step(u, *y);
    else
      dukf_->predict(u);
  } else {
    Eigen::MatrixXd q = Eigen::MatrixXd::Zero(5, 5);
    q.topLeftCorner(3, 3) = cfg_.Qx * dt;
    q.bottomRightCorner(2, 2) = cfg_.Qw * dt;
    joint_->setProcessNoise(q);
    joint_->predict(u);
    if (y) joint_->correct(*y, u);
  }
}

LeaderVelocityEstimate LeaderVelocityDukf::update(double t, double ell, double alpha, double theta,
                                                  double v_own, double w_own) {
  if (!std::isfinite(ell) || !std::isfinite(alpha) || !std::isfinite(theta) ||
      !std::isfinite(v_own) || !std::isfinite(w_own) || !std::isfinite(t))
    throw core::InputError("LeaderVelocityDukf::update: non-finite input");
  const Eigen::Vector3d y(ell, alpha, theta);
  if (started() && (t - t_last_ > cfg_.max_gap || t < t_last_)) reset();
  if (!started()) {
    if (cfg_.x0) {
      start(*cfg_.x0, cfg_.Px0);
    } else {
      // Centred on the measurement, with the prior P_x0 fused with it:
      // P = (P_x0⁻¹ + Hᵀ R_n⁻¹ H)⁻¹, y = H x = (ℓ, α, β − α).
      const Eigen::Vector3d yc = y - cfg_.n_bias;
      const Eigen::Vector3d x0(yc(0), core::wrapAngle(yc(1)), core::wrapAngle(yc(1) + yc(2)));
      Eigen::Matrix3d h;
      h << 1, 0, 0, 0, 1, 0, 0, -1, 1;
      const Eigen::Matrix3d info = cfg_.Px0.inverse() + h.transpose() * cfg_.Rn.inverse() * h;
      start(x0, symmetrized(info.inverse()));
    }
    t_last_ = t;
    // A given prior: fuse this first measurement without a time update.
    if (cfg_.x0) advance(0.0, v_own, w_own, &y);
    refreshEstimate(t);
    return est_;
  }
  const double dt = t - t_last_;
  t_last_ = t;
  try {
    advance(dt, v_own, w_own, &y);
  } catch (const core::Error&) {
    // The filter diverged (non-finite update): restart from this measurement.
    reset();
    return update(t, ell, alpha, theta, v_own, w_own);
  }
  refreshEstimate(t);
  return est_;
}

LeaderVelocityEstimate LeaderVelocityDukf::predict(double t, double v_own, double w_own) {
  if (!started()) return est_;
  if (t - t_last_ > cfg_.max_gap) {
    reset();
    return est_;
  }
  const double dt = t - t_last_;
  if (dt <= 0.0) return est_;
  t_last_ = t;
  try {
    advance(dt, v_own, w_own, nullptr);
  } catch (const core::Error&) {
    reset();
    return est_;
  }
  refreshEstimate(t);
  return est_;
}

void LeaderVelocityDukf::refreshEstimate(double t) {
  const Eigen::VectorXd x = dukf_ ? dukf_->state() : Eigen::VectorXd(joint_->state().head(3));
  const Eigen::VectorXd w = dukf_ ? dukf_->parameters() : Eigen::VectorXd(joint_->state().tail(2));
  est_.valid = true;
  est_.t = t;
  est_.ell = x(0);
  est_.alpha = x(1);
  est_.beta = x(2);
  est_.theta = core::wrapAngle(x(2) - x(1));
  est_.v_leader = w(0);
  est_.w_leader = w(1);
  est_.P_state =
      dukf_ ? dukf_->stateCovariance() : Eigen::MatrixXd(joint_->covariance().topLeftCorner(3, 3));
  est_.P_leader = dukf_ ? dukf_->parameterCovariance()
                        : Eigen::MatrixXd(joint_->covariance().bottomRightCorner(2, 2));
}

}  // namespace visform::estimation
