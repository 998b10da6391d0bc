#pragma once
// Unscented Kalman filter for state estimation, Algorithm 2 (§3.3), additive
// process and measurement noise:
//   time update         χ = σ(x̂, P);  χ* = f(χ, u);  x̂⁻ = Σ Wm χ*;
//                       P⁻ = Σ Wc (χ* − x̂⁻)(χ* − x̂⁻)ᵀ + R_v
//   measurement update  χ = σ(x̂⁻, P⁻) (redrawn);  Y = h(χ, u);  ŷ⁻ = Σ Wm Y
//                       P_yy = Σ Wc (Y − ŷ⁻)(·)ᵀ + R_n,  P_xy = Σ Wc (χ − x̂⁻)(Y − ŷ⁻)ᵀ
//                       K = P_xy P_yy⁻¹,  x̂ = x̂⁻ + K (y − ŷ⁻),  P = P⁻ − K P_yy Kᵀ
// (the printed last line has P_{x,k−1}; it is P⁻_k). Means are taken as
// χ0 + Σ W (χi − χ0) with the model's residual, so angle states average correctly.

#include <Eigen/Core>

#include "visform/estimation/model_functions.hpp"
#include "visform/estimation/unscented_transform.hpp"

namespace visform::estimation {

struct UkfModel {
  TransitionFn f;
  MeasurementFn h;
  ResidualFn x_residual;    // optional
  ResidualFn y_residual;    // optional
  NormalizeFn x_normalize;  // optional
};

class Ukf {
 public:
  Ukf(UkfModel model, Eigen::VectorXd x0, Eigen::MatrixXd P0, Eigen::MatrixXd Rv,
      Eigen::MatrixXd Rn, UnscentedParams params = {});

  void predict(const Eigen::VectorXd& u);
  void correct(const Eigen::VectorXd& y, const Eigen::VectorXd& u);

  const Eigen::VectorXd& state() const { return x_; }
  const Eigen::MatrixXd& covariance() const { return P_; }
  const Eigen::VectorXd& innovation() const { return innovation_; }
  void setState(const Eigen::VectorXd& x, const Eigen::MatrixXd& P);
  void setModel(UkfModel model);  // e.g. new parameters (dual UKF)
  void setProcessNoise(const Eigen::MatrixXd& Rv);
  void setMeasurementNoise(const Eigen::MatrixXd& Rn);

 private:
  UkfModel model_;
  UnscentedParams params_;
  Eigen::VectorXd x_;
  Eigen::MatrixXd P_, Rv_, Rn_;
  Eigen::VectorXd innovation_;
};

// Weighted mean of the columns of `pts` taken around column 0 with `r`.
Eigen::VectorXd sigmaMean(const Eigen::MatrixXd& pts, const Eigen::VectorXd& wm,
                          const ResidualFn& r);

}  // namespace visform::estimation
