#include "spec_follower.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "visform/core/angles.hpp"
#include "visform/core/error.hpp"
#include "visform/model/second_order.hpp"

namespace visform::control {

namespace {

double sgn(double x) { return (x > 0.0) - (x < 0.0); }

bool finiteView(const LeaderView& v) {
  if (!v.valid) return true;
  bool ok = std::isfinite(v.ell) && std::isfinite(v.alpha) && std::isfinite(v.theta);
  if (v.rates) ok = ok && v.rates->allFinite();
  if (v.leader_u) ok = ok && v.leader_u->allFinite();
  if (v.leader_du) ok = ok && v.leader_du->allFinite();
  return ok;
}

void require(bool ok, const std::string& what) {
  if (!ok) throw core::InputError("follower controller: " + what);
}

}  // namespace

SpecFollower::SpecFollower(const LawConfig& cfg, const RobotLimits& self, const FollowerSpec& spec)
    : cfg_(cfg),
      self_(self),
      spec_(spec),
      est_{RelativeEstimator(cfg.hgo_alpha, cfg.hgo_eps, cfg.hgo_saturation),
           RelativeEstimator(cfg.hgo_alpha, cfg.hgo_eps, cfg.hgo_saturation)},
      backstep_(cfg) {
  require(spec.mode_leaders == 1 || spec.mode_leaders == 2, "mode_leaders must be 1 or 2");
  require(self.d >= 0.0, "camera offset d must be >= 0");
  require(self.vmax > 0 && self.wmax > 0 && self.Fmax > 0 && self.Tmax > 0,
          "vmax, wmax, Fmax, Tmax must be > 0");
  require(cfg.k1 > 0 && cfg.k2 > 0, "gains k1, k2 must be > 0");
  require(cfg.beta1 >= 0 && cfg.beta2 >= 0, "beta1, beta2 must be >= 0");
  require(cfg.eps0 > 0, "eps0 must be > 0");
  require(cfg.hgo_eps > 0 && cfg.backstep_eps > 0, "hgo_eps and backstep_eps must be > 0");
  require(cfg.kz > 0, "kz must be > 0");
  require(self.d > 0 || (cfg.vmin > 0 && cfg.vmin < self.vmax), "d = 0 needs 0 < vmin < vmax");
  require(cfg.ell_min > 0, "ell_min must be > 0");
  require(cfg.omega_max > 0, "omega_max must be > 0");
  require(cfg.hgo_alpha.size() >= 2, "hgo alpha needs at least 2 coefficients (rates are estimated)");
  require(spec.ell_d > cfg.ell_min, "desired ell must exceed ell_min");
  require(spec.mode_leaders == 1 || spec.second_d > cfg.ell_min, "desired ell_jk must exceed ell_min");
  require(cfg.string.heading_lag > 0 && cfg.string.turn_lag > 0 && cfg.string.v_floor > 0 &&
              cfg.string.min_lag > 0 && cfg.string.speed_memory > 0,
          "string: heading_lag, turn_lag, v_floor, min_lag and speed_memory must be > 0");
  require(cfg.string.headway >= 0, "string: headway must be >= 0");
  if (cfg.string.on && spec.mode_leaders == 1)
    string_.emplace(cfg.string, spec.ell_d, spec.second_d,
                    estimation::HighGainObserverConfig{cfg.hgo_alpha, cfg.hgo_eps, 1, {cfg.hgo_saturation}});
}

Command SpecFollower::step(const FollowerSample& sample, double dt) {
  const Eigen::Vector2d u_k(sample.v, sample.w);
  const int n = leaderCount();
  bool finite = std::isfinite(dt) && dt > 0 && u_k.allFinite();
  for (int i = 0; i < n; ++i) finite = finite && finiteView(sample.leaders[i]);
  if (!finite) {
    backstep_.reset();
    if (std::isfinite(dt) && dt > 0 && u_k.allFinite()) return stop(u_k, dt, CommandStatus::NonFiniteInput);
    Command c;
    c.status = CommandStatus::NonFiniteInput;
    return c;
  }

  for (int i = 0; i < n; ++i) est_[i].update(sample.leaders[i], sample.fresh, dt, modelAccel(i));
  heading_ += last_uk_(1) * dt;
  last_uk_ = u_k;
  for (int i = 0; i < n; ++i) {
    if (!sample.leaders[i].valid) {
      backstep_.reset();
      if (string_) string_->reset();
      return slowDown(u_k, dt, CommandStatus::LeaderLost);
    }
  }

  std::array<LeaderState, 2> ls;
  for (int i = 0; i < n; ++i) ls[i] = leaderState(i, sample.leaders[i], u_k);
  errors_ = spec_errors(ls);
  if (string_) {
    // The leader's heading and turn rate in the own odometry frame (eq 5.3).
    const LeaderState& L = ls[0];
    // Only a fresh measurement: held samples carry the HGO's prediction of
    // theta_ik, whose model of the own turning the drive may not follow.
    const std::optional<double> theta_i =
        sample.fresh ? std::optional<double>(heading_ + sample.leaders[0].theta) : std::nullopt;
    shaped_ = string_->update(theta_i, L.omega_i, u_k(0), dt);
  }
  for (int i = 0; i < n; ++i) {
    if (!(ls[i].x.ell >= cfg_.ell_min)) {
      backstep_.reset();
      return stop(u_k, dt, CommandStatus::CollisionGuard);
    }
  }
  if (n == 2 && std::abs(std::sin(ls[1].x.beta - ls[0].x.beta)) < cfg_.sin_delta_min) {
    backstep_.reset();
    return slowDown(u_k, dt, CommandStatus::TwoLeaderSingular);
  }
  return lawCommand(ls, u_k, dt);
}

Eigen::Vector3d SpecFollower::modelAccel(int i) const {
  if (!cfg_.hgo_model || !est_[i].initialized()) return Eigen::Vector3d::Zero();
  // eq 5.44's model term over the last period: eq 5.15 rows (valid for d = 0 too,
  // the leader's velocity eliminated through theta'), driven by the applied
  // (v_k', omega_k'); the leader's acceleration is the unknown part.
  const RelativeEstimate e = est_[i].estimate();
  const model::LfSecondOrder m = model::lfSecondOrder(e.x, e.rates, last_uk_, self_.d);
  const Eigen::Vector2d a = m.g * last_accel_ + m.g0;
  if (!a.allFinite()) return Eigen::Vector3d::Zero();
  return {a(0), a(1), -last_accel_(1)};  // theta'' = omega_i' − omega_k'
}

SpecFollower::LeaderState SpecFollower::leaderState(int i, const LeaderView& view,
                                                    const Eigen::Vector2d& u_k) const {
  const RelativeEstimate est = est_[i].estimate();
  LeaderState s;
  s.x = est.x;
  s.rates = est.rates;
  s.alpha_dot_est = est.rates.alpha_dot;
  // PSFB and RSFB use exact rates when the sample carries them; OFB never does.
  if (cfg_.kind != LawKind::Ofb && view.rates) {
    s.rates.ell_dot = (*view.rates)(0);
    s.rates.alpha_dot = (*view.rates)(1);
  }
  if (cfg_.kind == LawKind::Psfb) {
    if (view.leader_u) {
      s.rates.theta_dot = (*view.leader_u)(1) - u_k(1);  // eq 5.3
      s.omega_i = (*view.leader_u)(1);
    }
    s.u = view.leader_u ? *view.leader_u : model::leaderVelocity(s.x, s.rates, u_k, self_.d);
    s.du = view.leader_du ? *view.leader_du : Eigen::Vector2d::Zero();
  }
  return s;
}

Eigen::Vector2d SpecFollower::spec_errors(const std::array<LeaderState, 2>& ls) const {
  if (leaderCount() == 1) {  // eq 5.31, alpha wrapped
    return {spec_.ell_d - ls[0].x.ell, core::angleDiff(spec_.second_d, ls[0].x.alpha)};
  }
  return {spec_.ell_d - ls[0].x.ell, spec_.second_d - ls[1].x.ell};  // eq 5.36
}

Command SpecFollower::lawCommand(const std::array<LeaderState, 2>& ls, const Eigen::Vector2d& u_k,
                                 double dt) {
  const double d = self_.d;
  const bool d0 = d == 0.0;
  // Remark 5.1.4: the d = 0 transformation divides by v_k; keep it >= vmin
  // (forward motion), and keep the robot itself above vmin below.
  const double v_eff = std::max(u_k(0), cfg_.vmin);
  const double c = d0 ? v_eff : d;

  ErrorSystem es;
  es.e = errors_;
  Eigen::Matrix2d g;       // s rows of the input matrix (column 1: g_{*,2} for d = 0)
  Eigen::Matrix2d transform;
  if (leaderCount() == 1) {
    const LeaderState& L = ls[0];
    es.e_dot = -Eigen::Vector2d(L.rates.ell_dot, L.rates.alpha_dot);
    if (string_) {  // the time-varying spec (string_reference.hpp)
      es.e = {shaped_.s_d(0) - L.x.ell, core::angleDiff(shaped_.s_d(1), L.x.alpha)};
      es.e_dot(0) += shaped_.s_d_dot(0);
      es.e_dot(1) = shaped_.s_d_dot(1) - (shaped_.omega_known ? L.rates.alpha_dot : L.alpha_dot_est);
      es.sd_ddot = shaped_.s_d_ddot;
      // PSFB knows the leader's omega_i', which s_d'' and alpha'' then both carry.
      if (shaped_.omega_known && cfg_.kind == LawKind::Psfb) es.sd_ddot(1) -= L.du(1);
    }
    const model::LfSecondOrder m = d0 ? model::lfSecondOrderD0(L.x, L.rates, u_k(0))
                                      : model::lfSecondOrder(L.x, L.rates, u_k, d);
    g = m.g;
    es.g0bar = m.g0;
    es.gv_v = m.gv1 * L.u + m.gv2 * L.du;
    transform = model::lfInputTransform(L.x.ell, L.x.beta, c);  // eq 5.13 / 5.16
  } else {
    es.e_dot = -Eigen::Vector2d(ls[0].rates.ell_dot, ls[1].rates.ell_dot);
    const model::TwoLeaderState x = model::twoLeaderState(ls[0].x, ls[1].x);
    const model::TlfSecondOrder m =
        d0 ? model::tlfSecondOrderD0(x, ls[0].rates, ls[1].rates, u_k(0))
           : model::tlfSecondOrder(x, ls[0].rates, ls[1].rates, u_k, d);
    Eigen::Vector4d U, dU;
    U << ls[0].u, ls[1].u;
    dU << ls[0].du, ls[1].du;
    g = m.gS();
    es.g0bar = m.g0S();
    es.gv_v = (m.gv1 * U + m.gv2 * dU).head<2>();
    transform = model::tlfInputTransform(x.ik.beta, x.jk.beta, c);  // eq 5.24 / 5.27
  }
  const Eigen::Vector2d ubar = auxiliaryInput(cfg_, es);
  const Eigen::Vector2d input = transform * ubar;

  CommandStatus status = CommandStatus::Ok;
  double F = input(0);
  double T = input(1);
  if (d0) {
    // eq 5.53: input = (v_k', omega_d); omega_k' by backstepping (eq 5.54, 5.55).
    const double omega_d = std::clamp(input(1), -omegaBound(), omegaBound());
    T = backstep_.torque(omega_d, u_k(1), es.e, es.e_dot, g.col(1), dt);
    F = std::clamp(F, -self_.Fmax, self_.Fmax);
    F = std::max(F, std::min(self_.Fmax, (cfg_.vmin - u_k(0)) / dt));  // v stays >= vmin
    if (u_k(0) < cfg_.vmin) status = CommandStatus::BelowVmin;
  }
  return finish(F, T, u_k, dt, status);
}

Command SpecFollower::finish(double F, double T, const Eigen::Vector2d& u_k, double dt,
                             CommandStatus status) {
  F = std::clamp(F, -self_.Fmax, self_.Fmax);
  T = std::clamp(T, -self_.Tmax, self_.Tmax);
  Command c;
  c.v = std::clamp(u_k(0) + F * dt, -self_.vmax, self_.vmax);
  c.w = std::clamp(u_k(1) + T * dt, -omegaBound(), omegaBound());
  // (F, T) consistent with (v, w) after the velocity limits.
  c.F = std::clamp((c.v - u_k(0)) / dt, -self_.Fmax, self_.Fmax);
  c.T = std::clamp((c.w - u_k(1)) / dt, -self_.Tmax, self_.Tmax);
  c.status = status;
  if (!(std::isfinite(c.v) && std::isfinite(c.w) && std::isfinite(c.F) && std::isfinite(c.T))) {
    c = Command{0.0, 0.0, 0.0, 0.0, CommandStatus::InternalNonFinite};
  }
  last_accel_ = Eigen::Vector2d(c.F, c.T);
  return c;
}

Command SpecFollower::slowDown(const Eigen::Vector2d& u_k, double dt, CommandStatus status) {
  const double F = -sgn(u_k(0)) * std::min(cfg_.safe_decel, std::abs(u_k(0)) / dt);
  return finish(F, -u_k(1) / dt, u_k, dt, status);
}

Command SpecFollower::stop(const Eigen::Vector2d& u_k, double dt, CommandStatus status) {
  return finish(-u_k(0) / dt, -u_k(1) / dt, u_k, dt, status);
}

}  // namespace visform::control
