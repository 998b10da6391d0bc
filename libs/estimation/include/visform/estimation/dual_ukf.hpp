#pragma once
// Dual unscented Kalman filter (§4.4.3, [141]): a state UKF (Alg. 2) and a
// parameter UKF (Alg. 3) run side by side on
//   x_{k+1} = f(x_k, u_k, w_k) + v_k,   y_k = h(x_k, u_k, w_k) + n_k   (eq 4.57).
// The state filter treats the parameters as known (ŵ), the parameter filter
// treats the states as known (x̂), Fig. 4.13. Per sample k, given u_{k−1}, y_k:
//   1. parameter filter (Alg. 3) with g(x̂_{k−1}, w) = h(f(x̂_{k−1}, u_{k−1}, w), u_{k−1}, w),
//      measuring y_k (+ optional injected noise n′ ~ N(0, R_n′), §4.5);
//   2. state filter (Alg. 2): predict with f(·, u_{k−1}, ŵ_k), correct with y_k.
// "Open loop" evaluation (§4.5) feeds the true w to the state filter and the
// true x_{k−1} to the parameter filter through StepOverrides.
// There is no convergence guarantee with the DUKF (§4.4.3).

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>

#include "visform/core/rng.hpp"
#include "visform/estimation/model_functions.hpp"
#include "visform/estimation/ukf.hpp"
#include "visform/estimation/ukf_parameter_estimator.hpp"

namespace visform::estimation {

using DualFn = std::function<Eigen::VectorXd(const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                                             const Eigen::VectorXd& w)>;

struct DualUkfModel {
  DualFn f;                 // x_{k+1} = f(x_k, u_k, w)
  DualFn h;                 // y_k = h(x_k, u_k, w), include E[n] when the noise is biased
  ResidualFn x_residual;    // optional
  ResidualFn y_residual;    // optional
  NormalizeFn x_normalize;  // optional
};

struct DualUkfConfig {
  Eigen::MatrixXd Rv_x;          // state process noise (n × n)
  Eigen::MatrixXd Rn;            // measurement noise (p × p)
  UkfParameterConfig parameter;  // forgetting factor etc. of the parameter filter
  UnscentedParams ut;            // for the state filter
  Eigen::MatrixXd
      injection_cov;  // R_n′ of §4.5: noise added to y for the parameter filter (empty = none)
  // The parameter filter's measurement noise: R_n alone (the states "known",
  // as printed), or R_n plus the spread of h(f(x, u, ŵ)) over x ~ N(x̂, P_x)
  // and R_v,x — the output uncertainty the state error causes. Without it the
  // parameter filter explains state errors by w and can drift (not in the thesis).
  bool parameter_noise_includes_state = false;
  std::uint64_t injection_seed = 1;
};

struct StepOverrides {
  std::optional<Eigen::VectorXd> w_for_state;  // true w for the state filter (open loop)
  std::optional<Eigen::VectorXd>
      x_for_parameters;  // true x_{k−1} for the parameter filter (open loop)
};

class DualUkf {
 public:
  DualUkf(DualUkfModel model, Eigen::VectorXd x0, Eigen::MatrixXd Px0, Eigen::VectorXd w0,
          Eigen::MatrixXd Pw0, DualUkfConfig cfg);

  // One sample: u = u_{k−1} (input over the step), y = y_k.
  void step(const Eigen::VectorXd& u, const Eigen::VectorXd& y,
            const StepOverrides& overrides = {});
  // Time update only (no measurement this sample): state predicted with ŵ.
  void predict(const Eigen::VectorXd& u);

  const Eigen::VectorXd& state() const { return state_.state(); }
  const Eigen::MatrixXd& stateCovariance() const { return state_.covariance(); }
  const Eigen::VectorXd& parameters() const { return params_.parameters(); }
  const Eigen::MatrixXd& parameterCovariance() const { return params_.covariance(); }
  void setState(const Eigen::VectorXd& x, const Eigen::MatrixXd& P) { state_.setState(x, P); }
  // Process noise of the state filter and fixed random walk of the parameter
  // filter (e.g. scaled by a variable sample period).
  void setNoise(const Eigen::MatrixXd& Rv_x, const Eigen::MatrixXd& Rv_w);

 private:
  UkfModel stateModel(const Eigen::VectorXd& w) const;
  Eigen::MatrixXd stateOutputCovariance(const Eigen::VectorXd& x_prev,
                                        const Eigen::VectorXd& u) const;

  DualUkfModel model_;
  DualUkfConfig cfg_;
  Ukf state_;
  UkfParameterEstimator params_;
  core::Rng rng_;
  Eigen::MatrixXd injection_sqrt_;
};

}  // namespace visform::estimation
