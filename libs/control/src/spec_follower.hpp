#pragma once
// The follower controller behind makeFollowerController: one class for
// leader–follower and two-leader–follower specs, d = 0 (backstepping on omega,
// §5.4) and d != 0 (direct, eq 5.16 / 5.27), and the three laws PSFB, RSFB, OFB
// (they differ in ubar and in where the rates come from), each lf spec rigid
// (the thesis) or string-stable (LawConfig::string, string_reference.hpp).
// Private to libs/control.

#include <algorithm>
#include <array>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "visform/control/backstepping.hpp"
#include "visform/control/follower.hpp"
#include "visform/control/formation_law.hpp"
#include "visform/control/relative_estimator.hpp"
#include "visform/control/string_reference.hpp"
#include "visform/model/first_order.hpp"
#include "visform/model/polar_state.hpp"

namespace visform::control {

class SpecFollower final : public FollowerController {
 public:
  SpecFollower(const LawConfig& cfg, const RobotLimits& self, const FollowerSpec& spec);

  Command step(const FollowerSample& sample, double dt) override;
  Eigen::Vector2d errors() const override { return errors_; }

 private:
  // What the law knows about one leader at this period.
  struct LeaderState {
    model::LeaderFollowerState x;
    model::PolarRates rates;
    Eigen::Vector2d u = Eigen::Vector2d::Zero();   // leader velocity (PSFB: exact or reconstructed)
    Eigen::Vector2d du = Eigen::Vector2d::Zero();  // leader acceleration (PSFB: exact or 0)
    std::optional<double> omega_i;  // the leader's turn rate, when the sample carries it (PSFB)
    // The HGO's alpha' even where the sample has the exact one (RSFB): the
    // string reference's zeta' = alpha' + omega_i adds it to an observed
    // omega_i, and an exact rate beside an estimate's lag passes the leader's
    // fast turning through.
    double alpha_dot_est = 0.0;
  };

  int leaderCount() const { return spec_.mode_leaders == 2 ? 2 : 1; }
  double omegaBound() const { return std::min(self_.wmax, cfg_.omega_max); }
  LeaderState leaderState(int i, const LeaderView& view, const Eigen::Vector2d& u_k) const;
  Eigen::Vector2d spec_errors(const std::array<LeaderState, 2>& ls) const;
  Command lawCommand(const std::array<LeaderState, 2>& ls, const Eigen::Vector2d& u_k, double dt);

  // Safe modes. slowDown: decelerate at safe_decel and stop turning; stop: brake now.
  Command slowDown(const Eigen::Vector2d& u_k, double dt, CommandStatus status);
  Command stop(const Eigen::Vector2d& u_k, double dt, CommandStatus status);
  // Saturates (F, T) and fills the consistent velocity command.
  // Records them as the input applied over the next period.
  Command finish(double F, double T, const Eigen::Vector2d& u_k, double dt, CommandStatus status);
  // Known part of (ell'', alpha'', theta'') of leader i over the last period (HGO model).
  Eigen::Vector3d modelAccel(int i) const;

  LawConfig cfg_;
  RobotLimits self_;
  FollowerSpec spec_;
  std::array<RelativeEstimator, 2> est_;
  Backstepping backstep_;
  Eigen::Vector2d errors_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d last_accel_ = Eigen::Vector2d::Zero();  // last commanded (F, T)
  Eigen::Vector2d last_uk_ = Eigen::Vector2d::Zero();     // own (v, w) at the last period
  // lf with LawConfig::string on: the filtered leader heading, in the frame of
  // the own heading dead-reckoned from odometry.
  std::optional<StringReference> string_;
  ShapedSpec shaped_;
  double heading_ = 0.0;  // own heading since the start, from odometry [rad]
};

}  // namespace visform::control
