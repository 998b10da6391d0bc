#pragma once
// Leader–follower dual UKF (§4.4, §4.5): smooths the measured relative pose
// (ℓ, α, θ) of a leader and estimates the leader's unknown velocities (v, ω),
// from the follower's own (v, ω) (odometry).
//
// State x = (ℓ, α, β), β = α + θ; parameters w = (v_1, ω_1) (leader); input
// u = (v_2, ω_2) (follower). Continuous model (eq 4.56 rewritten in β; each
// term checked against finite differences of the two unicycles in the tests):
//   ℓ̇ = v1 cos α − v2 cos β − d ω2 sin β
//   α̇ = (−v1 sin α + v2 sin β − d ω2 cos β)/ℓ − ω1
//   β̇ = (−v1 sin α + v2 sin β − d ω2 cos β)/ℓ − ω2        (= α̇ + θ̇, θ̇ = ω1 − ω2)
// discretised with RK4 (eq 4.57); measurement y = (ℓ, α, θ) = (ℓ, α, β − α) + n,
// n ~ N(n̄, R_n) (the filter knows n̄, as in Alg. 1's h(x̂⁻, n̄)). x1, y1, θ1 of
// (4.56) are unobservable (§4.4.2) and not part of the filter.
//
// The parameter filter follows changes of the leader's velocity through a
// random walk (Q_w) and/or the forgetting factor of §3.4, and optionally uses
// the noise injection of §4.5 (R_n′ added to its copy of y). Mode Joint runs
// one UKF on (ℓ, α, β, v1, ω1) instead: not the thesis, but better here
// (see test_leader_velocity_dukf.cpp for the numbers of both).
// The defaults are the thesis' §4.5 values; set R_n (and n̄) to the vision
// system's actual noise.

#include <Eigen/Core>
#include <cstdint>
#include <optional>

#include "visform/estimation/dual_ukf.hpp"

namespace visform::estimation {

enum class LeaderFilterMode {
  Dual,   // §4.4.3: state UKF + parameter UKF side by side (the thesis)
  Joint,  // one UKF on the augmented state (ℓ, α, β, v1, ω1), v1, ω1 random walks (not in the
          // thesis)
};

struct LeaderVelocityDukfConfig {
  LeaderFilterMode mode = LeaderFilterMode::Dual;
  double d = 0.0;  // camera offset ahead of the follower's axle [m]
  // Initial state (ℓ, α, β) with covariance Px0; empty: the first measurement
  // (bias removed), with Px0 fused with R_n.
  std::optional<Eigen::Vector3d> x0;
  Eigen::Matrix3d Px0 = Eigen::Vector3d(10.0, 10.0, 10.0).asDiagonal();  // §4.5
  Eigen::Vector2d w0 = Eigen::Vector2d::Zero();                          // §4.5
  Eigen::Matrix2d Pw0 = Eigen::Vector2d(500.0, 0.01).asDiagonal();       // §4.5 (Figs 4.31–4.33)
  Eigen::Matrix3d Rn = Eigen::Vector3d(0.07, 0.03, 0.03).asDiagonal();   // §4.5, on (ℓ, α, θ)
  Eigen::Vector3d n_bias = Eigen::Vector3d::Zero();                      // n̄ = E[n]
  // State process noise density [unit²/s]; R_v = Qx dt per sample.
  Eigen::Matrix3d Qx = Eigen::Vector3d(1e-4, 1e-4, 1e-5).asDiagonal();
  // Parameter random-walk density [unit²/s] (R_v,w = Qw dt) and forgetting factor per sample.
  Eigen::Matrix2d Qw = Eigen::Vector2d(1e-3, 1e-5).asDiagonal();
  double forgetting = 1.0;
  Eigen::Vector2d max_parameter_variance =
      Eigen::Vector2d(500.0, 1.0);               // caps the forgetting inflation
  bool parameter_noise_includes_state = false;   // see DualUkfConfig (Dual mode)
  std::optional<Eigen::Matrix3d> injection_cov;  // R_n′ (§4.5: diag(0.0035, 0.015, 0.015))
  std::uint64_t injection_seed = 1;
  double max_substep = 0.01;  // RK4 sub-step of the model [s]
  double max_gap = 1.0;       // a longer gap between samples restarts the filter [s]
  double ell_min = 0.05;      // ℓ is kept above this inside the model [m]
  UnscentedParams ut;
};

struct LeaderVelocityEstimate {
  bool valid = false;
  double t = 0.0;
  double ell = 0.0, alpha = 0.0, beta = 0.0, theta = 0.0;  // smoothed relative pose
  double v_leader = 0.0, w_leader = 0.0;                   // estimated leader velocities
  Eigen::Matrix3d P_state = Eigen::Matrix3d::Zero();       // covariance of (ℓ, α, β)
  Eigen::Matrix2d P_leader = Eigen::Matrix2d::Zero();      // covariance of (v, ω)
};

class LeaderVelocityDukf {
 public:
  explicit LeaderVelocityDukf(LeaderVelocityDukfConfig cfg = {});

  // A measurement of the leader at time t [s] (ell [m], alpha, theta [rad]);
  // v_own, w_own: the follower's velocities over (t_prev, t]. The first call,
  // a call after a gap > max_gap or a time going backwards (re)starts the
  // filter from the measurement; so does a numerical divergence. Throws
  // core::InputError only for non-finite arguments.
  LeaderVelocityEstimate update(double t, double ell, double alpha, double theta, double v_own,
                                double w_own);
  // No measurement at time t (leader not seen): time update only (invalid
  // estimate once the gap exceeds max_gap).
  LeaderVelocityEstimate predict(double t, double v_own, double w_own);
  void reset();

  const LeaderVelocityEstimate& estimate() const { return est_; }
  const LeaderVelocityDukfConfig& config() const { return cfg_; }

 private:
  Eigen::VectorXd input(double dt, double v_own, double w_own) const;
  bool started() const { return dukf_.has_value() || joint_.has_value(); }
  void start(const Eigen::Vector3d& x0, const Eigen::Matrix3d& Px0);
  void advance(double dt, double v_own, double w_own, const Eigen::Vector3d* y);
  void refreshEstimate(double t);

  LeaderVelocityDukfConfig cfg_;
  std::optional<DualUkf> dukf_;
  std::optional<Ukf> joint_;
  LeaderVelocityEstimate est_;
  double t_last_ = 0.0;
};

// The dual-UKF model above, for custom experiments (e.g. the open-loop runs of
// §4.5 with StepOverrides). u = (v2, ω2, dt), w = (v1, ω1), x = (ℓ, α, β).
DualUkfModel leaderFollowerDualModel(double d, const Eigen::Vector3d& n_bias,
                                     double max_substep = 0.01, double ell_min = 0.05);
// The joint-UKF model: x = (ℓ, α, β, v1, ω1), u = (v2, ω2, dt), h as above.
UkfModel leaderFollowerJointModel(double d, const Eigen::Vector3d& n_bias,
                                  double max_substep = 0.01, double ell_min = 0.05);
// ẋ of the continuous model (for tests and simulations).
Eigen::Vector3d leaderFollowerRates(const Eigen::Vector3d& x, const Eigen::Vector2d& follower_u,
                                    const Eigen::Vector2d& leader_u, double d);

}  // namespace visform::estimation
