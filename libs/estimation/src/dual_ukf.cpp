#include "visform/estimation/dual_ukf.hpp"

#include <utility>

#include "visform/core/error.hpp"

namespace visform::estimation {

namespace {

const DualUkfModel& checked(const DualUkfModel& m) {
  if (!m.f || !m.h) throw core::InputError("DualUkf: model needs f and h");
  return m;
}

// Parameter map of the parameter filter: its "known x" is [x̂_{k−1}; u_{k−1}].
ParameterMapFn parameterMap(const DualUkfModel& m, Eigen::Index nx) {
  const DualFn f = m.f, h = m.h;
  return [f, h, nx](const Eigen::VectorXd& xu, const Eigen::VectorXd& w) {
    const Eigen::VectorXd x = xu.head(nx);
    const Eigen::VectorXd u = xu.tail(xu.size() - nx);
    return h(f(x, u, w), u, w);
  };
}

UkfParameterConfig parameterConfig(const DualUkfConfig& cfg, const DualUkfModel& m) {
  UkfParameterConfig p = cfg.parameter;
  if (!p.y_residual) p.y_residual = m.y_residual;
  return p;
}

}  // namespace

DualUkf::DualUkf(DualUkfModel model, Eigen::VectorXd x0, Eigen::MatrixXd Px0, Eigen::VectorXd w0,
                 Eigen::MatrixXd Pw0, DualUkfConfig cfg)
    : model_(checked(model)),
      cfg_(std::move(cfg)),
      state_(stateModel(w0), x0, std::move(Px0), cfg_.Rv_x, cfg_.Rn, cfg_.ut),
      params_(parameterMap(model_, x0.size()), std::move(w0), std::move(Pw0), cfg_.Rn,
              parameterConfig(cfg_, model_)),
      rng_(cfg_.injection_seed) {
  if (cfg_.injection_cov.size() != 0) {
    if (cfg_.injection_cov.rows() != cfg_.Rn.rows() || cfg_.injection_cov.cols() != cfg_.Rn.cols())
      throw core::InputError("DualUkf: injection_cov must have the size of Rn");
    injection_sqrt_ = matrixSqrt(cfg_.injection_cov);
  }
}

UkfModel DualUkf::stateModel(const Eigen::VectorXd& w) const {
  UkfModel m;
  const DualFn f = model_.f, h = model_.h;
  m.f = [f, w](const Eigen::VectorXd& x, const Eigen::VectorXd& u) { return f(x, u, w); };
  m.h = [h, w](const Eigen::VectorXd& x, const Eigen::VectorXd& u) { return h(x, u, w); };
  m.x_residual = model_.x_residual;
  m.y_residual = model_.y_residual;
  m.x_normalize = model_.x_normalize;
  return m;
}

void DualUkf::step(const Eigen::VectorXd& u, const Eigen::VectorXd& y,
                   const StepOverrides& overrides) {
  const Eigen::VectorXd x_prev =
      overrides.x_for_parameters ? *overrides.x_for_parameters : state_.state();
  Eigen::VectorXd xu(x_prev.size() + u.size());
  xu << x_prev, u;
  // 1. Parameter filter, states taken as known.
  Eigen::VectorXd y_par = y;
  if (injection_sqrt_.size() != 0) {
    Eigen::VectorXd z(y.size());
    for (Eigen::Index i = 0; i < z.size(); ++i) z(i) = rng_.normal();
    y_par += injection_sqrt_ * z;
  }
  if (cfg_.parameter_noise_includes_state)
    params_.setMeasurementNoise(cfg_.Rn + stateOutputCovariance(x_prev, u));
  params_.update(xu, y_par);
  // 2. State filter, parameters taken as known.
  const Eigen::VectorXd w = overrides.w_for_state ? *overrides.w_for_state : params_.parameters();
  state_.setModel(stateModel(w));
  state_.predict(u);
  state_.correct(y, u);
}

Eigen::MatrixXd DualUkf::stateOutputCovariance(const Eigen::VectorXd& x_prev,
                                               const Eigen::VectorXd& u) const {
  // Unscented transform of N(x̂_{k−1}, P_x) through f(·, u, ŵ), plus R_v,x, then through h.
  const Eigen::VectorXd& w = params_.parameters();
  const SigmaPoints sp = sigmaPoints(x_prev, state_.covariance(), cfg_.ut);
  Eigen::MatrixXd xs(x_prev.size(), sp.points.cols());
  for (Eigen::Index i = 0; i < xs.cols(); ++i) xs.col(i) = model_.f(sp.points.col(i), u, w);
  const Eigen::VectorXd xm = sigmaMean(xs, sp.wm, model_.x_residual);
  Eigen::MatrixXd px = cfg_.Rv_x;
  for (Eigen::Index i = 0; i < xs.cols(); ++i) {
    const Eigen::VectorXd dx = residual(model_.x_residual, xs.col(i), xm);
    px += sp.wc(i) * dx * dx.transpose();
  }
  const SigmaPoints sq = sigmaPoints(xm, px, cfg_.ut);
  Eigen::MatrixXd ys(cfg_.Rn.rows(), sq.points.cols());
  for (Eigen::Index i = 0; i < ys.cols(); ++i) ys.col(i) = model_.h(sq.points.col(i), u, w);
  const Eigen::VectorXd ym = sigmaMean(ys, sq.wm, model_.y_residual);
  Eigen::MatrixXd py = Eigen::MatrixXd::Zero(ys.rows(), ys.rows());
  for (Eigen::Index i = 0; i < ys.cols(); ++i) {
    const Eigen::VectorXd dy = residual(model_.y_residual, ys.col(i), ym);
    py += sq.wc(i) * dy * dy.transpose();
  }
  return symmetrized(py);
}

void DualUkf::setNoise(const Eigen::MatrixXd& Rv_x, const Eigen::MatrixXd& Rv_w) {
  state_.setProcessNoise(Rv_x);
  params_.setProcessNoise(Rv_w);
}

void DualUkf::predict(const Eigen::VectorXd& u) {
  state_.setModel(stateModel(params_.parameters()));
  state_.predict(u);
}

}  // namespace visform::estimation
