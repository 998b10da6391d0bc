#include "visform/estimation/ukf_parameter_estimator.hpp"

#include <Eigen/Dense>
#include <utility>

#include "visform/core/error.hpp"

namespace visform::estimation {

UkfParameterEstimator::UkfParameterEstimator(ParameterMapFn g, Eigen::VectorXd w0,
                                             Eigen::MatrixXd Pw0, Eigen::MatrixXd Rn,
                                             UkfParameterConfig cfg)
    : g_(std::move(g)),
      cfg_(std::move(cfg)),
      w_(std::move(w0)),
      P_(std::move(Pw0)),
      Rn_(std::move(Rn)) {
  const auto n = w_.size();
  if (!g_) throw core::InputError("UkfParameterEstimator: g is empty");
  if (P_.rows() != n || P_.cols() != n)
    throw core::InputError("UkfParameterEstimator: Pw0 must be nw x nw");
  if (!(cfg_.forgetting > 0.0 && cfg_.forgetting <= 1.0))
    throw core::InputError("UkfParameterEstimator: forgetting factor must be in (0, 1]");
  if (cfg_.Rv.size() != 0 && (cfg_.Rv.rows() != n || cfg_.Rv.cols() != n))
    throw core::InputError("UkfParameterEstimator: Rv must be nw x nw");
  if (cfg_.max_variance.size() != 0 && cfg_.max_variance.size() != n)
    throw core::InputError("UkfParameterEstimator: max_variance must have nw entries");
  if (Rn_.rows() != Rn_.cols()) throw core::InputError("UkfParameterEstimator: Rn must be square");
}

void UkfParameterEstimator::setParameters(const Eigen::VectorXd& w, const Eigen::MatrixXd& P) {
  if (w.size() != w_.size() || P.rows() != w_.size() || P.cols() != w_.size())
    throw core::InputError("UkfParameterEstimator::setParameters: wrong size");
  w_ = w;
  P_ = P;
}

void UkfParameterEstimator::setProcessNoise(const Eigen::MatrixXd& Rv) {
  if (Rv.size() != 0 && (Rv.rows() != w_.size() || Rv.cols() != w_.size()))
    throw core::InputError("UkfParameterEstimator::setProcessNoise: Rv must be nw x nw");
  cfg_.Rv = Rv;
}

void UkfParameterEstimator::setMeasurementNoise(const Eigen::MatrixXd& Rn) {
  if (Rn.rows() != Rn.cols())
    throw core::InputError("UkfParameterEstimator::setMeasurementNoise: Rn must be square");
  Rn_ = Rn;
}

void UkfParameterEstimator::update(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  // Time update: P⁻ = P + (λ⁻¹ − 1) P + R_v.
  bool inflate = cfg_.forgetting < 1.0;
  if (inflate && cfg_.max_variance.size() != 0)
    inflate = (P_.diagonal().array() < cfg_.max_variance.array()).all();
  Eigen::MatrixXd pm = inflate ? Eigen::MatrixXd(P_ / cfg_.forgetting) : P_;
  if (cfg_.Rv.size() != 0) pm += cfg_.Rv;

  const SigmaPoints sp = sigmaPoints(w_, pm, cfg_.ut);
  const Eigen::VectorXd yhat = g_(x, w_);
  if (y.size() != yhat.size() || Rn_.rows() != y.size())
    throw core::InputError(
        "UkfParameterEstimator::update: measurement size does not match g or Rn");
  Eigen::MatrixXd pyy = Rn_;
  Eigen::MatrixXd pwy = Eigen::MatrixXd::Zero(w_.size(), y.size());
  for (Eigen::Index i = 0; i < sp.points.cols(); ++i) {
    const Eigen::VectorXd dy = residual(cfg_.y_residual, g_(x, sp.points.col(i)), yhat);
    pyy += sp.wc(i) * dy * dy.transpose();
    pwy += sp.wc(i) * (sp.points.col(i) - w_) * dy.transpose();
  }
  const Eigen::MatrixXd k = pyy.ldlt().solve(pwy.transpose()).transpose();
  innovation_ = residual(cfg_.y_residual, y, yhat);
  const Eigen::VectorXd w = w_ + k * innovation_;
  if (!w.allFinite() || !k.allFinite())
    throw core::Error("UkfParameterEstimator::update: non-finite update (measurement or model)");
  w_ = w;
  P_ = symmetrized(pm - k * pyy * k.transpose());
}

}  // namespace visform::estimation
