#include "visform/estimation/ekf.hpp"

#include <Eigen/Dense>
#include <utility>

#include "visform/core/error.hpp"

namespace visform::estimation {

Ekf::Ekf(EkfModel model, Eigen::VectorXd x0, Eigen::MatrixXd P0, Eigen::MatrixXd Rv,
         Eigen::MatrixXd Rn)
    : model_(std::move(model)),
      x_(std::move(x0)),
      P_(std::move(P0)),
      Rv_(std::move(Rv)),
      Rn_(std::move(Rn)) {
  if (!model_.f || !model_.h) throw core::InputError("Ekf: model needs f and h");
  const auto n = x_.size();
  if (P_.rows() != n || P_.cols() != n || Rv_.rows() != n || Rv_.cols() != n)
    throw core::InputError("Ekf: P0 and Rv must be n x n");
  if (Rn_.rows() != Rn_.cols()) throw core::InputError("Ekf: Rn must be square");
}

void Ekf::setState(const Eigen::VectorXd& x, const Eigen::MatrixXd& P) {
  if (x.size() != x_.size() || P.rows() != x_.size() || P.cols() != x_.size())
    throw core::InputError("Ekf::setState: wrong size");
  x_ = x;
  P_ = P;
}

void Ekf::predict(const Eigen::VectorXd& u) {
  const Eigen::MatrixXd a =
      model_.f_jacobian
          ? model_.f_jacobian(x_, u)
          : numericJacobian([&](const Eigen::VectorXd& x) { return model_.f(x, u); }, x_);
  const Eigen::VectorXd x = model_.f(x_, u);
  if (!x.allFinite() || !a.allFinite())
    throw core::Error("Ekf::predict: the model produced a non-finite state");
  x_ = normalized(model_.x_normalize, x);
  P_ = symmetrized(a * P_ * a.transpose() + Rv_);
}

void Ekf::correct(const Eigen::VectorXd& y, const Eigen::VectorXd& u) {
  const Eigen::VectorXd yhat = model_.h(x_, u);
  if (y.size() != yhat.size() || Rn_.rows() != y.size())
    throw core::InputError("Ekf::correct: measurement size does not match h or Rn");
  const Eigen::MatrixXd c =
      model_.h_jacobian
          ? model_.h_jacobian(x_, u)
          : numericJacobian([&](const Eigen::VectorXd& x) { return model_.h(x, u); }, x_);
  const Eigen::MatrixXd s = c * P_ * c.transpose() + Rn_;
  const Eigen::MatrixXd k = s.ldlt().solve(c * P_).transpose();  // P Cᵀ S⁻¹ (S, P symmetric)
  innovation_ = residual(model_.y_residual, y, yhat);
  const Eigen::VectorXd x = x_ + k * innovation_;
  if (!x.allFinite() || !k.allFinite())
    throw core::Error("Ekf::correct: non-finite update (measurement or model)");
  x_ = normalized(model_.x_normalize, x);
  const auto n = x_.size();
  const Eigen::MatrixXd ikc = Eigen::MatrixXd::Identity(n, n) - k * c;
  P_ = symmetrized(ikc * P_ * ikc.transpose() + k * Rn_ * k.transpose());
}

}  // namespace visform::estimation
