#include "visform/estimation/high_gain_observer.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <string>
#include <utility>

#include "visform/core/error.hpp"

namespace visform::estimation {
namespace {

double factorial(int k) {
  double f = 1.0;
  for (int i = 2; i <= k; ++i) f *= i;
  return f;
}

// Transition matrix of an r-chain of integrators in coordinates scaled by
// h^(i-1): (Φ_s)_{ij} = 1/(j-i)!, independent of h.
Eigen::MatrixXd scaledTransition(int r) {
  Eigen::MatrixXd phi = Eigen::MatrixXd::Zero(r, r);
  for (int i = 0; i < r; ++i)
    for (int j = i; j < r; ++j) phi(i, j) = 1.0 / factorial(j - i);
  return phi;
}

Eigen::VectorXcd hurwitzRoots(const std::vector<double>& alpha) {
  const int r = static_cast<int>(alpha.size());
  // Companion matrix of s^r + α_1 s^(r-1) + .. + α_r.
  Eigen::MatrixXd comp = Eigen::MatrixXd::Zero(r, r);
  for (int j = 0; j < r; ++j) comp(0, j) = -alpha[j];
  for (int i = 1; i < r; ++i) comp(i, i - 1) = 1.0;
  Eigen::EigenSolver<Eigen::MatrixXd> es(comp, false);
  return es.eigenvalues();
}

}  // namespace

HighGainObserver::HighGainObserver(const HighGainObserverConfig& cfg)
    : r_(static_cast<int>(cfg.alpha.size())), m_(cfg.channels), eps_(cfg.eps), alpha_(cfg.alpha) {
  if (r_ < 1) throw core::InputError("HighGainObserver: alpha must hold at least one coefficient");
  if (m_ < 1) throw core::InputError("HighGainObserver: channels must be >= 1");
  if (!(eps_ > 0.0) || !std::isfinite(eps_))
    throw core::InputError("HighGainObserver: eps must be > 0, got " + std::to_string(eps_));
  poles_ = hurwitzRoots(alpha_);
  for (int i = 0; i < r_; ++i) {
    if (!(poles_(i).real() < 0.0))
      throw core::InputError("HighGainObserver: alpha is not Hurwitz (root with real part " +
                             std::to_string(poles_(i).real()) + ")");
  }
  sat_ = Eigen::VectorXd::Constant(r_, std::numeric_limits<double>::infinity());
  const auto ns = static_cast<int>(cfg.saturation.size());
  if (ns == 1) {
    for (int k = 1; k < r_; ++k) sat_(k) = cfg.saturation[0];
  } else if (ns == r_ - 1 && ns > 0) {
    for (int k = 1; k < r_; ++k) sat_(k) = cfg.saturation[k - 1];
  } else if (ns != 0) {
    throw core::InputError("HighGainObserver: saturation must have 0, 1 or r-1 = " +
                           std::to_string(r_ - 1) + " values");
  }
  for (int k = 1; k < r_; ++k)
    if (!(sat_(k) > 0.0)) throw core::InputError("HighGainObserver: saturation bounds must be > 0");
  x_ = Eigen::MatrixXd::Zero(m_, r_);
}

HighGainObserver::HighGainObserver(std::vector<double> alpha, double eps, int channels,
                                   double saturation)
    : HighGainObserver(HighGainObserverConfig{std::move(alpha), eps, channels, {saturation}}) {}

void HighGainObserver::reset(const Eigen::VectorXd& y) {
  reset(y, Eigen::MatrixXd::Zero(m_, r_ - 1));
}

void HighGainObserver::reset(const Eigen::VectorXd& y, const Eigen::MatrixXd& derivatives) {
  if (y.size() != m_) throw core::InputError("HighGainObserver::reset: y has the wrong size");
  if (derivatives.rows() != m_ || derivatives.cols() != r_ - 1)
    throw core::InputError("HighGainObserver::reset: derivatives must be m x (r-1)");
  x_.col(0) = y;
  x_.rightCols(r_ - 1) = derivatives;
  initialized_ = true;
  elapsed_ = 0.0;
}

void HighGainObserver::predict(double dt) { predict(dt, Eigen::VectorXd::Zero(m_)); }

void HighGainObserver::predict(double dt, const Eigen::VectorXd& input) {
  if (!(dt >= 0.0) || !std::isfinite(dt))
    throw core::InputError("HighGainObserver::predict: dt must be finite and >= 0");
  if (input.size() != m_)
    throw core::InputError("HighGainObserver::predict: input has the wrong size");
  if (dt == 0.0) return;
  if (initialized_) {
    // x̂ ← Φ(dt) x̂ + Γ(dt) φ0, exact for a chain of integrators with held input.
    const Eigen::MatrixXd phi = transition(dt);
    Eigen::VectorXd gamma(r_);
    for (int i = 0; i < r_; ++i) gamma(i) = std::pow(dt, r_ - i) / factorial(r_ - i);
    x_ = (x_ * phi.transpose() + input * gamma.transpose()).eval();
  }
  elapsed_ += dt;
}

void HighGainObserver::correct(const Eigen::VectorXd& y) {
  if (y.size() != m_) throw core::InputError("HighGainObserver::correct: y has the wrong size");
  if (!initialized_) {
    reset(y);
    return;
  }
  if (elapsed_ <= 0.0) return;
  if (elapsed_ != cached_h_) {
    cached_gain_ = sampledGain(elapsed_);
    cached_h_ = elapsed_;
  }
  const Eigen::VectorXd innovation = y - x_.col(0);
  x_ += innovation * cached_gain_.transpose();
  elapsed_ = 0.0;
}

void HighGainObserver::step(double dt, const Eigen::VectorXd& y) {
  predict(dt);
  correct(y);
}

void HighGainObserver::step(double dt, const Eigen::VectorXd& y, const Eigen::VectorXd& input) {
  predict(dt, input);
  correct(y);
}

Eigen::MatrixXd HighGainObserver::estimate() const {
  Eigen::MatrixXd e = x_;
  for (int k = 1; k < r_; ++k) e.col(k) = e.col(k).cwiseMax(-sat_(k)).cwiseMin(sat_(k));
  return e;
}

Eigen::VectorXd HighGainObserver::derivative(int k) const {
  if (k < 0 || k >= r_) throw core::InputError("HighGainObserver::derivative: order out of range");
  return estimate().col(k);
}

Eigen::VectorXd HighGainObserver::continuousGain() const {
  Eigen::VectorXd h(r_);
  for (int i = 0; i < r_; ++i) h(i) = alpha_[i] / std::pow(eps_, i + 1);
  return h;
}

Eigen::MatrixXd HighGainObserver::transition(double h) const {
  Eigen::MatrixXd phi = Eigen::MatrixXd::Zero(r_, r_);
  for (int i = 0; i < r_; ++i)
    for (int j = i; j < r_; ++j) phi(i, j) = std::pow(h, j - i) / factorial(j - i);
  return phi;
}

Eigen::VectorXd HighGainObserver::sampledGain(double h) const {
  if (!(h > 0.0)) throw core::InputError("HighGainObserver::sampledGain: h must be > 0");
  using Cd = std::complex<double>;
  const Eigen::MatrixXd phi = scaledTransition(r_);
  // Desired characteristic polynomial q(z) = Π (z − z_i), z_i = exp(p_i h/ε),
  // evaluated at Φ_s (Ackermann).
  Eigen::MatrixXcd q = Eigen::MatrixXcd::Identity(r_, r_);
  for (int i = 0; i < r_; ++i) {
    const Cd zi = std::exp(poles_(i) * (h / eps_));
    q = (q * (phi.cast<Cd>() - zi * Eigen::MatrixXcd::Identity(r_, r_))).eval();
  }
  // Observability matrix of (Φ_s, e_1ᵀ).
  Eigen::MatrixXd obs(r_, r_);
  Eigen::RowVectorXd row = Eigen::RowVectorXd::Unit(r_, 0);
  for (int i = 0; i < r_; ++i) {
    obs.row(i) = row;
    row = row * phi;
  }
  const Eigen::VectorXd er = Eigen::VectorXd::Unit(r_, r_ - 1);
  // Predictor gain Lp places eig(Φ_s − Lp e_1ᵀ); the filter gain is L = Φ_s⁻¹ Lp,
  // since (I − L e_1ᵀ) Φ_s and Φ_s (I − L e_1ᵀ) = Φ_s − Lp e_1ᵀ share eigenvalues.
  const Eigen::VectorXd lp = q.real() * obs.partialPivLu().solve(er);
  const Eigen::VectorXd ls = phi.partialPivLu().solve(lp);
  Eigen::VectorXd gain(r_);
  for (int i = 0; i < r_; ++i) gain(i) = ls(i) / std::pow(h, i);  // undo the h^(i-1) scaling
  return gain;
}

}  // namespace visform::estimation
