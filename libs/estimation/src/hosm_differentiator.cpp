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
  if (derivatives.size() != n_)
    throw core::InputError("HosmDifferentiator::reset: need n derivatives");
  z_(0) = f;
  z_.tail(n_) = derivatives;
  initialized_ = true;
  computeRates(f);
}

void HosmDifferentiator::update(double dt, double f) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw core::InputError("HosmDifferentiator::update: dt must be > 0");
  if (!initialized_) {
    reset(f);
    return;
  }
  // Advance z from the previous sample's time to now with the previous sample:
  // explicit Euler of eq 3.20 plus the Taylor terms Σ_{j≥2} dt^j/j! z_{i+j} of
  // the chain of integrators (Livne & Levant's discrete differentiator), which
  // keeps the sampled accuracy at O(dt^{n−i+1}) for z_i.
  Eigen::VectorXd z_new = z_;
  for (int i = 0; i < n_; ++i) {
    z_new(i) += dt * v_(i);
    double term = dt;
    for (int j = 2; i + j <= n_; ++j) {
      term *= dt / j;
      z_new(i) += term * z_(i + j);
    }
  }
  z_new(n_) += dt * zn_dot_;
  z_ = z_new;
  computeRates(f);
}

void HosmDifferentiator::computeRates(double f) {
  // eq 3.20
  double prev = f;
  for (int i = 0; i < n_; ++i) {
    const double p = static_cast<double>(n_ - i) / (n_ - i + 1);
    v_(i) = -lambda_[i] * signedPow(z_(i) - prev, p) + z_(i + 1);
    prev = v_(i);
  }
  zn_dot_ = -lambda_[n_] * sign(z_(n_) - v_(n_ - 1));
}

double HosmDifferentiator::derivative(int i) const {
  if (i < 0 || i > n_) throw core::InputError("HosmDifferentiator::derivative: order out of range");
  return z_(i);
}

}  // namespace visform::estimation
