#pragma once
// Extended Kalman filter, Algorithm 1 (§3.2), additive noise (B = D = I):
//   time update         x̂⁻ = f(x̂, u),  P⁻ = A P Aᵀ + R_v,  A = ∂f/∂x|x̂
//   measurement update  K = P⁻ Cᵀ (C P⁻ Cᵀ + R_n)⁻¹,  C = ∂h/∂x|x̂⁻
//                       x̂ = x̂⁻ + K (y − h(x̂⁻)),  P = (I − K C) P⁻
// P is updated in Joseph form (equal in exact arithmetic, stays symmetric PSD).
// Jacobians default to central finite differences.

#include <Eigen/Core>

#include "visform/estimation/model_functions.hpp"

namespace visform::estimation {

struct EkfModel {
  TransitionFn f;
  MeasurementFn h;
  JacobianFn f_jacobian;    // optional: ∂f/∂x
  JacobianFn h_jacobian;    // optional: ∂h/∂x
  ResidualFn y_residual;    // optional: y − ŷ (angles)
  NormalizeFn x_normalize;  // optional
};

class Ekf {
 public:
  Ekf(EkfModel model, Eigen::VectorXd x0, Eigen::MatrixXd P0, Eigen::MatrixXd Rv,
      Eigen::MatrixXd Rn);

  void predict(const Eigen::VectorXd& u);
  void correct(const Eigen::VectorXd& y, const Eigen::VectorXd& u);

  const Eigen::VectorXd& state() const { return x_; }
  const Eigen::MatrixXd& covariance() const { return P_; }
  const Eigen::VectorXd& innovation() const { return innovation_; }  // last y − h(x̂⁻)
  void setState(const Eigen::VectorXd& x, const Eigen::MatrixXd& P);

 private:
  EkfModel model_;
  Eigen::VectorXd x_;
  Eigen::MatrixXd P_, Rv_, Rn_;
  Eigen::VectorXd innovation_;
};

}  // namespace visform::estimation
