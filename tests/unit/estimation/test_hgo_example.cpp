// §3.5.1: the HGO (α1, α2) = (2, 1) on system (3.11) with the output-feedback
// law u = −x̂2³ − x̂1 − x̂2, x0 = [0.1, 0], x̂0 = [0, 0], continuous measurement
// (observer corrected at every 0.1 ms plant step). Smaller ε converges faster
// but peaks higher (Figs. 3.7, 3.8); saturating the control removes the
// damage of the peak (Fig. 3.9).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "example_system.hpp"
#include "visform/core/rng.hpp"
#include "visform/estimation/high_gain_observer.hpp"

namespace visform::estimation {
namespace {

constexpr double kH = 1e-4;  // plant and observer sub-step [s]
constexpr double kDuration = 10.0;

struct HgoRun {
  double t_converged = 0.0;  // last time |x2 − x̂2| > 0.01
  double peak_xhat2 = 0.0;   // max |x̂2|
  double peak_u = 0.0;       // max |u|
  double max_dev = 0.0;      // max |x − x_sf| against the state-feedback trajectory
  double final_norm = 0.0;
  double rms_err_late = 0.0;  // rms |x2 − x̂2| over t ∈ [5, 10] s
  bool finite = true;
};

// on_estimate: law 3.13 on x̂ (else 3.12 on x); u_sat: bound on |u| (∞: none);
// noise_sd: output noise std.
HgoRun runHgo(double eps, bool on_estimate, double u_sat, double noise_sd = 0.0,
              std::uint64_t seed = 3) {
  HighGainObserver hgo({2.0, 1.0}, eps);
  hgo.reset(Eigen::VectorXd::Zero(1));
  core::Rng rng(seed);
  Eigen::VectorXd x(2), xsf(2);
  x << 0.1, 0.0;
  xsf = x;
  HgoRun r;
  double sum_late = 0.0;
  int n_late = 0;
  const int steps = static_cast<int>(kDuration / kH);
  for (int k = 0; k < steps; ++k) {
    const Eigen::VectorXd xhat = hgo.estimate().row(0).transpose();
    const double u = std::clamp(test::law312(on_estimate ? xhat : x), -u_sat, u_sat);
    const double usf = test::law312(xsf);
    x = rk4Step([&](const Eigen::VectorXd& s) { return test::sys311(s, u); }, x, kH);
    xsf = rk4Step([&](const Eigen::VectorXd& s) { return test::sys311(s, usf); }, xsf, kH);
    if (!x.allFinite() || x.norm() > 1e6) {
      r.finite = false;
      return r;
    }
    const double y = x(0) + (noise_sd > 0.0 ? rng.normal(0.0, noise_sd) : 0.0);
    hgo.step(kH, Eigen::VectorXd::Constant(1, y));
    const double t = (k + 1) * kH;
    r.peak_u = std::max(r.peak_u, std::abs(u));
    r.peak_xhat2 = std::max(r.peak_xhat2, std::abs(hgo.estimate()(0, 1)));
    if (std::abs(hgo.estimate()(0, 1) - x(1)) > 0.01) r.t_converged = t;
    r.max_dev = std::max(r.max_dev, (x - xsf).cwiseAbs().maxCoeff());
    if (t >= 5.0) {
      sum_late += std::pow(hgo.estimate()(0, 1) - x(1), 2);
      ++n_late;
    }
  }
  r.final_norm = x.norm();
  r.rms_err_late = std::sqrt(sum_late / n_late);
  return r;
}

void print(const char* name, const HgoRun& r) {
  std::printf(
      "%-30s converged %.4f s  peak x̂2 %.3f  peak |u| %.3f  max dev %.4f  |x(10)| %.1e  rms e2 "
      "%.1e%s\n",
      name, r.t_converged, r.peak_xhat2, r.peak_u, r.max_dev, r.final_norm, r.rms_err_late,
      r.finite ? "" : "  DIVERGED");
}

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(HgoExample, SmallerEpsConvergesFasterAndPeaksHigher) {
  // Fig. 3.7: law 3.12 on the true state, the HGO only observes.
  const HgoRun a = runHgo(0.1, false, kInf), b = runHgo(0.01, false, kInf);
  print("3.12, eps 0.1", a);
  print("3.12, eps 0.01", b);
  EXPECT_LT(b.t_converged, 0.2 * a.t_converged);  // boundary layer ~ ε
  EXPECT_GT(b.peak_xhat2, 5.0 * a.peak_xhat2);    // peaking ~ 1/ε
  EXPECT_LT(b.rms_err_late, a.rms_err_late);
}

TEST(HgoExample, PeakingReachesTheControlAndSaturationBoundsIt) {
  // Fig. 3.8: law 3.13 on x̂: the control peaks ~ (1/ε)³ through −x̂2³.
  const HgoRun a = runHgo(0.1, true, kInf), b = runHgo(0.01, true, kInf);
  print("3.13, eps 0.1", a);
  print("3.13, eps 0.01", b);
  ASSERT_TRUE(a.finite && b.finite);
  EXPECT_GT(b.peak_u, 20.0 * a.peak_u);
  EXPECT_LT(a.final_norm, 1e-2);
  EXPECT_LT(b.final_norm, 1e-2);
  // Fig. 3.9: u = sat(−x̂2³ − x̂1 − x̂2), |u| ≤ 1: bounded, and the trajectory
  // stays close to state feedback.
  const double u_max = 1.0;
  const HgoRun sat = runHgo(0.01, true, u_max);
  print("3.13, eps 0.01, |u| <= 1", sat);
  EXPECT_LE(sat.peak_u, u_max);
  EXPECT_LT(sat.max_dev, 0.2 * b.max_dev);
  // ε = 0.001: the unsaturated peak destroys the closed loop (x2³ escapes);
  // saturated, the output feedback recovers state feedback closely.
  const HgoRun free3 = runHgo(0.001, true, kInf), sat3 = runHgo(0.001, true, u_max);
  print("3.13, eps 0.001", free3);
  print("3.13, eps 0.001, |u| <= 1", sat3);
  ASSERT_TRUE(sat3.finite);
  EXPECT_FALSE(free3.finite);
  EXPECT_LE(sat3.peak_u, u_max);
  EXPECT_LT(sat3.max_dev, sat.max_dev);
  EXPECT_LT(sat3.max_dev, 0.01);
}

TEST(HgoExample, NoiseDegradesSmallEpsMost) {
  // Fig. 3.10: the HGO widens the bandwidth, so output noise N(0, 3e-6) hurts
  // the rate estimate more for small ε (while without noise small ε is better).
  const double sd = std::sqrt(3e-6);
  const HgoRun a = runHgo(0.1, true, 1.0, sd), b = runHgo(0.01, true, 1.0, sd);
  print("3.13 sat, eps 0.1, noise", a);
  print("3.13 sat, eps 0.01, noise", b);
  ASSERT_TRUE(a.finite && b.finite);
  EXPECT_GT(b.rms_err_late, 3.0 * a.rms_err_late);
}

}  // namespace
}  // namespace visform::estimation
