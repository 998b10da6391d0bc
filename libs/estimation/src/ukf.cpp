#include "visform/estimation/ukf.hpp"

#include <Eigen/Dense>
#include <utility>

#include "visform/core/error.hpp"

namespace visform::estimation {

Eigen::VectorXd sigmaMean(const Eigen::MatrixXd& pts, const Eigen::VectorXd& wm,
                          const ResidualFn& r) {
  const Eigen::VectorXd c = pts.col(0);
  Eigen::VectorXd acc = Eigen::VectorXd::Zero(c.size());
  for (Eigen::Index i = 1; i < pts.cols(); ++i) acc += wm(i) * residual(r, pts.col(i), c);
  return c + acc;  // Σ wm = 1
}

Ukf::Ukf(UkfModel model, Eigen::VectorXd x0, Eigen::MatrixXd P0, Eigen::MatrixXd Rv,
         Eigen::MatrixXd Rn, UnscentedParams params)
    : model_(std::move(model)),
      params_(params),
      x_(std::move(x0)),
      P_(std::move(P0)),
      Rv_(std::move(Rv)),
      Rn_(std::move(Rn)) {
  if (!model_.f || !model_.h) throw core::InputError("Ukf: model needs f and h");
  const auto n = x_.size();
  if (P_.rows() != n || P_.cols() != n || Rv_.rows() != n || Rv_.cols() != n)
    throw core::InputError("Ukf: P0 and Rv must be n x n");
  if (Rn_.rows() != Rn_.cols()) throw core::InputError("Ukf: Rn must be square");
}

void Ukf::setState(const Eigen::VectorXd& x, const Eigen::MatrixXd& P) {
  if (x.size() != x_.size() || P.rows() != x_.size() || P.cols() != x_.size())
    throw core::InputError("Ukf::setState: wrong size");
  x_ = x;
  P_ = P;
}

void Ukf::setModel(UkfModel model) {
  if (!model.f || !model.h) throw core::InputError("Ukf::setModel: model needs f and h");
  model_ = std::move(model);
}

void Ukf::setProcessNoise(const Eigen::MatrixXd& Rv) {
  if (Rv.rows() != x_.size() || Rv.cols() != x_.size())
    throw core::InputError("Ukf: Rv must be n x n");
  Rv_ = Rv;
}

void Ukf::setMeasurementNoise(const Eigen::MatrixXd& Rn) {
  if (Rn.rows() != Rn_.rows() || Rn.cols() != Rn_.cols())
    throw core::InputError("Ukf: Rn has the wrong size");
  Rn_ = Rn;
}

void Ukf::predict(const Eigen::VectorXd& u) {
  const SigmaPoints sp = sigmaPoints(x_, P_, params_);
  Eigen::MatrixXd chi(x_.size(), sp.points.cols());
  for (Eigen::Index i = 0; i < chi.cols(); ++i) chi.col(i) = model_.f(sp.points.col(i), u);
  const Eigen::VectorXd xm = sigmaMean(chi, sp.wm, model_.x_residual);
  Eigen::MatrixXd p = Rv_;
  for (Eigen::Index i = 0; i < chi.cols(); ++i) {
    const Eigen::VectorXd dx = residual(model_.x_residual, chi.col(i), xm);
    p += sp.wc(i) * dx * dx.transpose();
  }
  if (!xm.allFinite() || !p.allFinite())
    throw core::Error("Ukf::predict: the model produced a non-finite state");
  x_ = normalized(model_.x_normalize, xm);
  P_ = symmetrized(p);
}

void Ukf::correct(const Eigen::VectorXd& y, const Eigen::VectorXd& u) {
  const SigmaPoints sp = sigmaPoints(x_, P_, params_);
  const Eigen::VectorXd y0 = model_.h(sp.points.col(0), u);
  if (y.size() != y0.size() || Rn_.rows() != y.size())
    throw core::InputError("Ukf::correct: measurement size does not match h or Rn");
  Eigen::MatrixXd ys(y0.size(), sp.points.cols());
  ys.col(0) = y0;
  for (Eigen::Index i = 1; i < ys.cols(); ++i) ys.col(i) = model_.h(sp.points.col(i), u);
  const Eigen::VectorXd ym = sigmaMean(ys, sp.wm, model_.y_residual);
  Eigen::MatrixXd pyy = Rn_;
  Eigen::MatrixXd pxy = Eigen::MatrixXd::Zero(x_.size(), y.size());
  for (Eigen::Index i = 0; i < ys.cols(); ++i) {
    const Eigen::VectorXd dy = residual(model_.y_residual, ys.col(i), ym);
    const Eigen::VectorXd dx = residual(model_.x_residual, sp.points.col(i), x_);
    pyy += sp.wc(i) * dy * dy.transpose();
    pxy += sp.wc(i) * dx * dy.transpose();
  }
  const Eigen::MatrixXd k = pyy.ldlt().solve(pxy.transpose()).transpose();
  innovation_ = residual(model_.y_residual, y, ym);
  const Eigen::VectorXd x = x_ + k * innovation_;
  if (!x.allFinite() || !k.allFinite())
    throw core::Error("Ukf::correct: non-finite update (measurement or model)");
  x_ = normalized(model_.x_normalize, x);
  P_ = symmetrized(P_ - k * pyy * k.transpose());
}

}  // namespace visform::estimation
