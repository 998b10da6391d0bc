// §3.6: Levant's HOSM differentiators of order 1 (eq 3.21, λ = (2.8, 0.75))
// and 2 (eq 3.22, λ = (7.5, 5.0, 1.5)): exact after a finite transient without
// noise (Theorem 3.6.1, to the O(τ^{n−i+1}) accuracy of sampling), and error
// ~ μ_i η^{(n−i+1)/(n+1)} with noise bounded by η (Theorem 3.6.2).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "example_system.hpp"
#include "visform/core/error.hpp"
#include "visform/core/rng.hpp"
#include "visform/estimation/hosm_differentiator.hpp"

namespace visform::estimation {
namespace {

const std::vector<double> kOrder1 = {2.8, 0.75};      // §3.6.1, eq 3.21
const std::vector<double> kOrder2 = {7.5, 5.0, 1.5};  // §3.6.1, eq 3.22

// System (3.11) under law (3.12) (or 3.13 on the differentiator's estimate),
// observed by a HOSM differentiator of y = x1. Returns the max errors of z_i
// against y^(i) over t ∈ [t0, 10] s, and the final |x|.
struct ExampleRun {
  std::vector<double> err;
  double t_settle = 0.0;  // last time |z1 − x2| > 1e-3
  double final_norm = 0.0;
};

ExampleRun runExample(const std::vector<double>& lambda, double tau, bool on_estimate,
                      double noise_sd, double t0 = 3.0) {
  HosmDifferentiator d(lambda);
  const int n = d.order();
  core::Rng rng(7);
  Eigen::VectorXd x(2);
  x << 0.1, 0.0;
  d.reset(0.0);  // x̂0 = [0, 0]
  ExampleRun r;
  r.err.assign(n + 1, 0.0);
  const int steps = static_cast<int>(std::round(10.0 / tau));
  for (int k = 0; k < steps; ++k) {
    Eigen::VectorXd xhat(2);
    xhat << d.z()(0), d.z()(1);
    const double u = test::law312(on_estimate ? xhat : x);
    x = test::plantStep([&](const Eigen::VectorXd& s) { return test::sys311(s, u); }, x, tau, 1);
    d.update(tau, x(0) + (noise_sd > 0.0 ? rng.normal(0.0, noise_sd) : 0.0));
    const double t = (k + 1) * tau;
    // y = x1, ẏ = x2, ÿ = x2³ + u (u held over the step; the next u is used at t).
    const double u_next = test::law312(x);
    const double truth[3] = {x(0), x(1), x(1) * x(1) * x(1) + u_next};
    if (std::abs(d.z()(1) - x(1)) > 1e-3) r.t_settle = t;
    if (t >= t0)
      for (int i = 0; i <= n; ++i) r.err[i] = std::max(r.err[i], std::abs(d.z()(i) - truth[i]));
  }
  r.final_norm = x.norm();
  return r;
}

TEST(HosmDifferentiator, FirstOrderIsExactAfterFiniteTransient) {
  const ExampleRun coarse = runExample(kOrder1, 1e-3, false, 0.0);
  const ExampleRun fine = runExample(kOrder1, 1e-4, false, 0.0);
  std::printf(
      "order 1, tau 1e-3: settle %.3f s, err z0 %.2e z1 %.2e; tau 1e-4: settle %.3f s, err z0 %.2e "
      "z1 %.2e\n",
      coarse.t_settle, coarse.err[0], coarse.err[1], fine.t_settle, fine.err[0], fine.err[1]);
  EXPECT_LT(fine.t_settle, 3.0);  // finite transient
  // Accuracy of the sampled differentiator: z0 ~ τ², z1 ~ τ.
  EXPECT_LT(fine.err[1], 2e-4);
  EXPECT_GT(coarse.err[1] / fine.err[1], 5.0);
  EXPECT_GT(coarse.err[0] / fine.err[0], 30.0);
}

TEST(HosmDifferentiator, SecondOrderIsExactAfterFiniteTransient) {
  const ExampleRun coarse = runExample(kOrder2, 1e-3, false, 0.0);
  const ExampleRun fine = runExample(kOrder2, 1e-4, false, 0.0);
  std::printf(
      "order 2, tau 1e-3: err z0 %.2e z1 %.2e z2 %.2e; tau 1e-4: settle %.3f s, err z0 %.2e z1 "
      "%.2e z2 %.2e\n",
      coarse.err[0], coarse.err[1], coarse.err[2], fine.t_settle, fine.err[0], fine.err[1],
      fine.err[2]);
  EXPECT_LT(fine.t_settle, 3.0);
  // z0 ~ τ³, z1 ~ τ², z2 ~ τ: the second order removes the first order's
  // chattering from the rate estimate (Fig. 3.12 vs 3.11).
  EXPECT_LT(fine.err[1], 1e-5);
  EXPECT_GT(coarse.err[1] / fine.err[1], 30.0);
  EXPECT_GT(coarse.err[2] / fine.err[2], 5.0);
  const ExampleRun first = runExample(kOrder1, 1e-4, false, 0.0);
  EXPECT_LT(fine.err[1], 0.1 * first.err[1]);
}

TEST(HosmDifferentiator, ClosedLoopWithNoiseStabilises) {
  // Figs. 3.13–3.14: order 2, law 3.13 on the estimate, output noise N(0, 3e-6).
  const ExampleRun r = runExample(kOrder2, 1e-3, true, std::sqrt(3e-6));
  std::printf("order 2 closed loop with noise: |x(10)| %.2e, err z1 (t>3) %.2e\n", r.final_norm,
              r.err[1]);
  EXPECT_LT(r.final_norm, 5e-3);
  EXPECT_LT(r.err[1], 2e-2);
}

// Max |z_i − f0^(i)| over t ∈ [5, 20] s for f0 = 0.5 sin t plus i.i.d. noise
// uniform in [−η, η], sampled at τ = 1e-4 s.
std::vector<double> noisyErrors(const std::vector<double>& lambda, double eta) {
  const double tau = 1e-4;
  HosmDifferentiator d(lambda);
  core::Rng rng(42);
  std::vector<double> err(d.order() + 1, 0.0);
  d.reset(0.0);
  for (int k = 1; k <= 200000; ++k) {
    const double t = k * tau;
    d.update(tau, 0.5 * std::sin(t) + rng.uniform(-eta, eta));
    const double truth[3] = {0.5 * std::sin(t), 0.5 * std::cos(t), -0.5 * std::sin(t)};
    if (t >= 5.0)
      for (int i = 0; i <= d.order(); ++i) err[i] = std::max(err[i], std::abs(d.z()(i) - truth[i]));
  }
  return err;
}

// Least-squares slope of log(err_i) against log(eta).
std::vector<double> slopes(const std::vector<double>& lambda, const std::vector<double>& etas) {
  std::vector<std::vector<double>> errs;
  for (double eta : etas) errs.push_back(noisyErrors(lambda, eta));
  const int n = static_cast<int>(lambda.size()) - 1;
  std::vector<double> s(n + 1);
  for (int i = 0; i <= n; ++i) {
    double mx = 0, my = 0;
    for (size_t k = 0; k < etas.size(); ++k) {
      mx += std::log(etas[k]);
      my += std::log(errs[k][i]);
    }
    mx /= etas.size();
    my /= etas.size();
    double sxy = 0, sxx = 0;
    for (size_t k = 0; k < etas.size(); ++k) {
      sxy += (std::log(etas[k]) - mx) * (std::log(errs[k][i]) - my);
      sxx += std::pow(std::log(etas[k]) - mx, 2);
    }
    s[i] = sxy / sxx;
  }
  for (size_t k = 0; k < etas.size(); ++k) {
    std::printf("  n=%d eta %.0e:", n, etas[k]);
    for (double e : errs[k]) std::printf(" %.2e", e);
    std::printf("\n");
  }
  return s;
}

TEST(HosmDifferentiator, NoiseErrorScalesAsTheorem362) {
  // Expected exponents (n − i + 1)/(n + 1): n = 1: (1, 1/2); n = 2: (1, 2/3, 1/3).
  // Noise ranges are chosen where noise dominates the O(τ) sampling floor and
  // the estimates are not yet saturated by the gains.
  const std::vector<double> s1 = slopes(kOrder1, {1e-6, 1e-5, 1e-4, 1e-3});
  std::printf("order 1 slopes: z0 %.3f (1), z1 %.3f (0.5)\n", s1[0], s1[1]);
  EXPECT_NEAR(s1[0], 1.0, 0.12);
  EXPECT_NEAR(s1[1], 0.5, 0.12);
  const std::vector<double> s2 = slopes(kOrder2, {1e-8, 1e-7, 1e-6, 1e-5});
  std::printf("order 2 slopes: z0 %.3f (1), z1 %.3f (0.667), z2 %.3f (0.333)\n", s2[0], s2[1],
              s2[2]);
  EXPECT_NEAR(s2[0], 1.0, 0.12);
  EXPECT_NEAR(s2[1], 2.0 / 3.0, 0.12);
  EXPECT_NEAR(s2[2], 1.0 / 3.0, 0.12);
}

// Last time |z1 − f0'| > 1e-2 for f0 = 0.5 sin t + 1, started at z = (0, 0).
double settleTime(const std::vector<double>& lambda) {
  const double tau = 1e-4;
  HosmDifferentiator d(lambda);
  d.reset(0.0);
  double settle = 0.0;
  for (int k = 1; k <= 100000; ++k) {
    const double t = k * tau;
    d.update(tau, 0.5 * std::sin(t) + 1.0);
    if (std::abs(d.z()(1) - 0.5 * std::cos(t)) > 1e-2) settle = t;
  }
  return settle;
}

TEST(HosmDifferentiator, LargerGainsConvergeFaster) {
  // §3.6.1: "the larger the parameters, the faster the convergence". Gains
  // scaled as for a 4× Lipschitz constant (λ0 ×√4, λ1 ×4) settle sooner.
  const double t_thesis = settleTime(kOrder1);
  const double t_large = settleTime({2.0 * kOrder1[0], 4.0 * kOrder1[1]});
  std::printf("settling of z1 from z = 0: thesis gains %.3f s, 4x-L gains %.3f s\n", t_thesis,
              t_large);
  EXPECT_LT(t_thesis, 10.0);
  EXPECT_LT(t_large, 0.7 * t_thesis);
}

TEST(HosmDifferentiator, LevantGainsAndErrors) {
  const HosmDifferentiator d = HosmDifferentiator::forLipschitz(1, 4.0);
  EXPECT_NEAR(d.lambda()[0], 1.5 * 2.0, 1e-12);
  EXPECT_NEAR(d.lambda()[1], 1.1 * 4.0, 1e-12);
  EXPECT_THROW(HosmDifferentiator({1.0}), core::InputError);
  EXPECT_THROW(HosmDifferentiator({1.0, -1.0}), core::InputError);
  HosmDifferentiator e(kOrder1);
  e.update(0.01, 2.0);  // first sample initialises
  EXPECT_TRUE(e.initialized());
  EXPECT_DOUBLE_EQ(e.value(), 2.0);
  EXPECT_THROW(e.update(0.0, 1.0), core::InputError);
}

}  // namespace
}  // namespace visform::estimation
