#include "visform/estimation/hosm_differentiator.hpp"

#include <array>
#include <cmath>
#include <string>
#include <utility>

#include "visform/core/error.hpp"

namespace visform::estimation {
namespace {

double sign(double a) { return (a > 0.0) - (a < 0.0); }

// |a|^p sign(a)
double signedPow(double a, double p) { return std::pow(std::abs(a), p) * sign(a); }

}  // namespace

HosmDifferentiator::HosmDifferentiator(std::vector<double> lambda)
    : n_(static_cast<int>(lambda.size()) - 1), lambda_(std::move(lambda)) {
  if (n_ < 1) throw core::InputError("HosmDifferentiator: need at least lambda_0 and lambda_1");
  for (double l : lambda_)
    if (!(l > 0.0)) throw core::InputError("HosmDifferentiator: gains must be > 0");
  z_ = Eigen::VectorXd::Zero(n_ + 1);
  v_ = Eigen::VectorXd::Zero(n_);
}

HosmDifferentiator HosmDifferentiator::forLipschitz(int n, double L) {
  constexpr std::array<double, 6> kLevant = {1.1, 1.5, 2.0, 3.0, 5.0, 8.0};
  if (n < 1 || n > 5) throw core::InputError("HosmDifferentiator::forLipschitz: n must be 1..5");
  if (!(L > 0.0)) throw core::InputError("HosmDifferentiator::forLipschitz: L must be > 0");
  std::vector<double> lambda(n + 1);
  for (int i = 0; i <= n; ++i) lambda[i] = kLevant[n - i] * std::pow(L, 1.0 / (n - i + 1));
  return HosmDifferentiator(std::move(lambda));
}

void HosmDifferentiator::reset(double f) { reset(f, Eigen::VectorXd::Zero(n_)); }

void HosmDifferentiator::reset(double f, const Eigen::VectorXd& derivatives) {
  if (derivatives.size() != n_) throw core::InputError("HosmDifferentiator::reset: need n derivatives");
  z_(0) = f;
  z_.tail(n_) = derivatives;
  v_.setZero();
  initialized_ = true;
}

void HosmDifferentiator::update(double dt, double f) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw core::InputError("HosmDifferentiator::update: dt must be > 0");
  if (!initialized_) {
    reset(f);
    return;
  }
  // eq 3.20
  double prev = f;
  for (int i = 0; i < n_; ++i) {
    const double p = static_cast<double>(n_ - i) / (n_ - i + 1);
    v_(i) = -lambda_[i] * signedPow(z_(i) - prev, p) + z_(i + 1);
    prev = v_(i);
  }
  const double zn_dot = -lambda_[n_] * sign(z_(n_) - v_(n_ - 1));
  for (int i = 0; i < n_; ++i) z_(i) += dt * v_(i);
  z_(n_) += dt * zn_dot;
}

double HosmDifferentiator::derivative(int i) const {
  if (i < 0 || i > n_) throw core::InputError("HosmDifferentiator::derivative: order out of range");
  return z_(i);
}

}  // namespace visform::estimation
