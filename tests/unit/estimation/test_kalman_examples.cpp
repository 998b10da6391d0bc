// §3.2.1 and §3.3.1: EKF (Alg. 1) and UKF (Alg. 2) on system (3.11) with the
// control laws (3.12) (true state) and (3.13) (estimated state), output noise
// N(0, 3e-6), x0 = [0.1, 0], x̂0 = [0, 0], P0 = diag(1, 1).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "example_system.hpp"
#include "visform/core/rng.hpp"
#include "visform/estimation/ekf.hpp"
#include "visform/estimation/ukf.hpp"

namespace visform::estimation {
namespace {

constexpr double kDt = 0.01;        // sample period [s]
constexpr double kNoiseVar = 3e-6;  // §3.2.1
constexpr double kDuration = 15.0;

TransitionFn model311() {
  return [](const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
    return rk4Step([&](const Eigen::VectorXd& s) { return test::sys311(s, u(0)); }, x, kDt);
  };
}

MeasurementFn output311() {
  return
      [](const Eigen::VectorXd& x, const Eigen::VectorXd&) { return Eigen::VectorXd(x.head(1)); };
}

struct RunResult {
  double final_state_norm = 0.0;
  double rms_err_x1 = 0.0, rms_err_x2 = 0.0;  // over t ≥ 2 s
  double max_err_x2_late = 0.0;               // over t ≥ 5 s
  double max_abs_u = 0.0;
};

// Filter: any object with predict(u), correct(y, u), state().
template <class Filter>
RunResult run(Filter& filter, bool control_on_estimate, std::uint64_t seed) {
  core::Rng rng(seed);
  Eigen::VectorXd x(2);
  x << 0.1, 0.0;
  RunResult r;
  double s1 = 0, s2 = 0;
  int n_rms = 0;
  const int steps = static_cast<int>(kDuration / kDt);
  for (int k = 0; k < steps; ++k) {
    const double u = control_on_estimate ? test::law312(filter.state()) : test::law312(x);
    r.max_abs_u = std::max(r.max_abs_u, std::abs(u));
    const Eigen::VectorXd uv = Eigen::VectorXd::Constant(1, u);
    x = test::plantStep([&](const Eigen::VectorXd& s) { return test::sys311(s, u); }, x, kDt);
    const Eigen::VectorXd y =
        Eigen::VectorXd::Constant(1, x(0) + rng.normal(0.0, std::sqrt(kNoiseVar)));
    filter.predict(uv);
    filter.correct(y, uv);
    const double t = (k + 1) * kDt;
    const Eigen::VectorXd e = filter.state() - x;
    if (t >= 2.0) {
      s1 += e(0) * e(0);
      s2 += e(1) * e(1);
      ++n_rms;
    }
    if (t >= 5.0) r.max_err_x2_late = std::max(r.max_err_x2_late, std::abs(e(1)));
  }
  r.final_state_norm = x.norm();
  r.rms_err_x1 = std::sqrt(s1 / n_rms);
  r.rms_err_x2 = std::sqrt(s2 / n_rms);
  return r;
}

Eigen::VectorXd xhat0() { return Eigen::VectorXd::Zero(2); }
Eigen::MatrixXd p0() { return Eigen::MatrixXd::Identity(2, 2); }
Eigen::MatrixXd rv() { return Eigen::MatrixXd::Identity(2, 2) * 1e-8; }
Eigen::MatrixXd rn() { return Eigen::MatrixXd::Constant(1, 1, kNoiseVar); }

void report(const std::string& name, const RunResult& r) {
  std::printf(
      "%-22s |x(15)| = %.2e  rms e1 = %.2e  rms e2 = %.2e  max e2 (t>5) = %.2e  max|u| = %.3f\n",
      name.c_str(), r.final_state_norm, r.rms_err_x1, r.rms_err_x2, r.max_err_x2_late, r.max_abs_u);
}

void expectStabilisedAndConverged(const RunResult& r, bool control_on_estimate) {
  // Closed loop ẍ1 + ẋ1 + x1 = 0 (poles −0.5 ± 0.87i): |x(15)| ≈ 0.1 e^{−7.5} ≈ 6e-5
  // with law 3.12; with law 3.13 the state is driven by the estimation error
  // (~4e-4) and settles at that level instead.
  EXPECT_LT(r.final_state_norm, control_on_estimate ? 2e-3 : 2e-4);
  // Noise std 1.7e-3 on y: the filter's x1 error is below the raw noise, x2 converges.
  EXPECT_LT(r.rms_err_x1, 0.5 * std::sqrt(kNoiseVar));  // half the raw noise std (seen ~0.22)
  EXPECT_LT(r.rms_err_x2, 1e-2);
  EXPECT_LT(r.max_err_x2_late, 1e-2);
}

TEST(KalmanExamples, EkfWithStateFeedback312) {
  Ekf ekf({model311(), output311(), {}, {}, {}, {}}, xhat0(), p0(), rv(), rn());
  const RunResult r = run(ekf, false, 11);
  report("EKF, law 3.12", r);
  expectStabilisedAndConverged(r, false);
}

TEST(KalmanExamples, EkfWithEstimateFeedback313) {
  Ekf ekf({model311(), output311(), {}, {}, {}, {}}, xhat0(), p0(), rv(), rn());
  const RunResult r = run(ekf, true, 12);
  report("EKF, law 3.13", r);
  expectStabilisedAndConverged(r, true);
}

TEST(KalmanExamples, EkfAnalyticJacobiansAgreeWithNumeric) {
  EkfModel numeric{model311(), output311(), {}, {}, {}, {}};
  EkfModel analytic = numeric;
  analytic.h_jacobian = [](const Eigen::VectorXd&, const Eigen::VectorXd&) {
    Eigen::MatrixXd c(1, 2);
    c << 1.0, 0.0;
    return c;
  };
  Ekf a(numeric, xhat0(), p0(), rv(), rn()), b(analytic, xhat0(), p0(), rv(), rn());
  const RunResult ra = run(a, true, 5), rb = run(b, true, 5);
  EXPECT_NEAR(ra.rms_err_x2, rb.rms_err_x2, 1e-9);
}

TEST(KalmanExamples, UkfWithStateFeedback312) {
  Ukf ukf({model311(), output311(), {}, {}, {}}, xhat0(), p0(), rv(), rn());
  const RunResult r = run(ukf, false, 11);
  report("UKF, law 3.12", r);
  expectStabilisedAndConverged(r, false);
}

TEST(KalmanExamples, UkfWithEstimateFeedback313) {
  Ukf ukf({model311(), output311(), {}, {}, {}}, xhat0(), p0(), rv(), rn());
  const RunResult r = run(ukf, true, 12);
  report("UKF, law 3.13", r);
  expectStabilisedAndConverged(r, true);
}

TEST(UnscentedTransform, CapturesMeanAndCovarianceOfQuadratic) {
  // x ~ N(μ, σ²): E[x²] = μ² + σ² exactly for the UT (2nd-order exact).
  Eigen::VectorXd mu = Eigen::VectorXd::Constant(1, 0.7);
  Eigen::MatrixXd var = Eigen::MatrixXd::Constant(1, 1, 0.09);
  for (const UnscentedParams& p :
       {UnscentedParams{1.0, 2.0, 0.0}, UnscentedParams{0.3, 2.0, 2.0}}) {
    const SigmaPoints sp = sigmaPoints(mu, var, p);
    double m = 0.0;
    for (Eigen::Index i = 0; i < sp.points.cols(); ++i)
      m += sp.wm(i) * sp.points(0, i) * sp.points(0, i);
    EXPECT_NEAR(m, 0.49 + 0.09, 1e-12);
    EXPECT_NEAR(sp.wm.sum(), 1.0, 1e-12);
  }
}

TEST(KalmanExamples, UkfSigmaPointSettingsAllConverge) {
  for (const UnscentedParams& p : {UnscentedParams{1.0, 2.0, 0.0}, UnscentedParams{1.0, 2.0, 1.0},
                                   UnscentedParams{0.5, 2.0, 0.0}}) {
    Ukf ukf({model311(), output311(), {}, {}, {}}, xhat0(), p0(), rv(), rn(), p);
    const RunResult r = run(ukf, true, 21);
    expectStabilisedAndConverged(r, true);
  }
}

}  // namespace
}  // namespace visform::estimation
