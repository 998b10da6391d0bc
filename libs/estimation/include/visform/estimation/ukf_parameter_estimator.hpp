#pragma once
// UKF for parameter estimation, Algorithm 3 (§3.4): learns w in y = g(x, w)
// from known x and measured y with the state-space model (eq 3.14)
//   w_{k+1} = w_k + v_k,   y_k = g(x_k, w_k) + n_k.
// Forgetting factor (§3.4): R_v,k = (λ_v⁻¹ − 1) P_w,k, i.e. P⁻ = P / λ_v
// with λ_v ∈ (0, 1] (1: no forgetting), plus an optional fixed R_v.
//   time update         ŵ⁻ = ŵ,  P⁻ = P/λ_v + R_v,  W = σ(ŵ⁻, P⁻),  D = g(x, W),
//                       ŷ = g(x, ŵ⁻)   (as printed; not the weighted mean of D)
//   measurement update  P_yy = Σ Wc (D − ŷ)(·)ᵀ + R_n,  P_wy = Σ Wc (W − ŵ⁻)(D − ŷ)ᵀ,
//                       K = P_wy P_yy⁻¹,  ŵ = ŵ⁻ + K (y − ŷ),  P = P⁻ − K P_yy Kᵀ
// With forgetting and no excitation P grows as λ_v^{−k}; `max_variance` caps
// the inflation (no inflation while any diagonal entry exceeds its cap).

#include <Eigen/Core>
#include <functional>

#include "visform/estimation/model_functions.hpp"
#include "visform/estimation/unscented_transform.hpp"

namespace visform::estimation {

using ParameterMapFn =
    std::function<Eigen::VectorXd(const Eigen::VectorXd& x, const Eigen::VectorXd& w)>;

struct UkfParameterConfig {
  double forgetting = 1.0;       // λ_v ∈ (0, 1]
  Eigen::MatrixXd Rv;            // optional fixed parameter random-walk covariance (empty = 0)
  Eigen::VectorXd max_variance;  // optional cap for the forgetting inflation (empty = none)
  UnscentedParams ut;
  ResidualFn y_residual;  // optional
};

class UkfParameterEstimator {
 public:
  UkfParameterEstimator(ParameterMapFn g, Eigen::VectorXd w0, Eigen::MatrixXd Pw0,
                        Eigen::MatrixXd Rn, UkfParameterConfig cfg = {});

  // One iteration of Algorithm 3 with the known x_k and measured y_k.
  void update(const Eigen::VectorXd& x, const Eigen::VectorXd& y);

  const Eigen::VectorXd& parameters() const { return w_; }
  const Eigen::MatrixXd& covariance() const { return P_; }
  const Eigen::VectorXd& innovation() const { return innovation_; }
  void setParameters(const Eigen::VectorXd& w, const Eigen::MatrixXd& P);
  void setProcessNoise(const Eigen::MatrixXd& Rv);  // the fixed R_v (nw x nw, or empty)
  void setMeasurementNoise(const Eigen::MatrixXd& Rn);

 private:
  ParameterMapFn g_;
  UkfParameterConfig cfg_;
  Eigen::VectorXd w_;
  Eigen::MatrixXd P_, Rn_;
  Eigen::VectorXd innovation_;
};

}  // namespace visform::estimation
