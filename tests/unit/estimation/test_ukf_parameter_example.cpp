// §3.4.1: UKF parameter estimation (Alg. 3) of w = [1.5, 1.0] in system (3.16)
// from ŵ0 = [0.1, 0.1], P_w0 = diag(50, 50), with the stabilising law
// u = −x2³ − 5 x1 − 3 x2. The parameter map is the one-step output prediction
//   g(x_k, w) = 10 · [x_k + ∫ (3.16) dt]_1 (RK4, u_k held),
// with the true x_k known (as in the thesis' open-loop "optimisation block")
// and y_{k+1} = 10 x1_{k+1} + n, n ~ N(0, 3e-6).

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "example_system.hpp"
#include "visform/core/error.hpp"
#include "visform/core/rng.hpp"
#include "visform/estimation/dual_ukf.hpp"
#include "visform/estimation/ukf_parameter_estimator.hpp"

namespace visform::estimation {
namespace {

constexpr double kNoiseVar = 3e-6;

enum class MapKind { Rk4, Euler };

struct ParamRun {
  Eigen::VectorXd w;        // final estimate
  Eigen::VectorXd w_at_2s;  // estimate after 2 s
  Eigen::MatrixXd P;
};

ParamRun runParameterExample(bool noisy, std::uint64_t seed, double dt = 0.01,
                             MapKind map = MapKind::Rk4) {
  const double duration = 20.0;
  const Eigen::Vector2d w_true(1.5, 1.0);
  const ParameterMapFn g = [dt, map](const Eigen::VectorXd& xu, const Eigen::VectorXd& w) {
    const Eigen::VectorXd x = xu.head(2);
    const double u = xu(2);
    const auto xdot = [&](const Eigen::VectorXd& s) { return test::sys316(s, w, u); };
    const Eigen::VectorXd xn =
        map == MapKind::Rk4 ? rk4Step(xdot, x, dt) : Eigen::VectorXd(x + dt * xdot(x));
    return Eigen::VectorXd::Constant(1, 10.0 * xn(0));
  };
  UkfParameterEstimator est(g, Eigen::Vector2d(0.1, 0.1), Eigen::Matrix2d::Identity() * 50.0,
                            Eigen::MatrixXd::Constant(1, 1, noisy ? kNoiseVar : 1e-10));
  core::Rng rng(seed);
  Eigen::VectorXd x(2);
  x << 0.1, 0.0;
  ParamRun r;
  const int steps = static_cast<int>(std::round(duration / dt));
  for (int k = 0; k < steps; ++k) {
    const double u = test::law316(x);
    Eigen::VectorXd xu(3);
    xu << x, u;
    x = test::plantStep([&](const Eigen::VectorXd& s) { return test::sys316(s, w_true, u); }, x, dt,
                        50);
    const double y = 10.0 * x(0) + (noisy ? rng.normal(0.0, std::sqrt(kNoiseVar)) : 0.0);
    est.update(xu, Eigen::VectorXd::Constant(1, y));
    if (k + 1 == static_cast<int>(std::round(2.0 / dt))) r.w_at_2s = est.parameters();
  }
  r.w = est.parameters();
  r.P = est.covariance();
  return r;
}

TEST(UkfParameterExample, ConvergesToTruthWithoutNoise) {
  const ParamRun r = runParameterExample(false, 1);
  std::printf("noiseless: w(2 s) = [%.5f, %.5f], w(20 s) = [%.6f, %.6f]\n", r.w_at_2s(0),
              r.w_at_2s(1), r.w(0), r.w(1));
  EXPECT_NEAR(r.w(0), 1.5, 1e-3);
  EXPECT_NEAR(r.w(1), 1.0, 1e-3);
  EXPECT_NEAR(r.w_at_2s(0), 1.5, 1e-2);  // converged within a couple of seconds
}

TEST(UkfParameterExample, NoisyOutputBiasesEstimateLikeTheThesis) {
  // Thesis Fig. 3.6: w(∞) = (1.4083, 0.9318), i.e. 6 % and 7 % low. The
  // regressor (x1, x2) decays with the closed loop (poles −0.5, −1), so after
  // a few seconds the output carries no information about w (no persistent
  // excitation) and the estimate freezes at whatever the noise made of it
  // during the transient: a seed-dependent error of 0–3 % (σ ≈ 0.03, 0.019).
  // The thesis' point is ~4.3 σ away from the truth under this filter's own
  // covariance, so noise alone does not explain it (see the Euler test below).
  double sum_abs0 = 0.0, sum_abs1 = 0.0, max_d_thesis = 0.0;
  const int seeds = 8;
  for (int s = 0; s < seeds; ++s) {
    const ParamRun r = runParameterExample(true, 100 + s);
    std::printf("noisy seed %d: w = [%.4f, %.4f]  (thesis 1.4083, 0.9318)  sd = [%.4f, %.4f]\n", s,
                r.w(0), r.w(1), std::sqrt(r.P(0, 0)), std::sqrt(r.P(1, 1)));
    // The filter's own covariance explains its error (consistency), and the
    // thesis' values are a plausible outcome of the same experiment.
    const Eigen::Vector2d e = r.w - Eigen::Vector2d(1.5, 1.0);
    const Eigen::Vector2d e_thesis = Eigen::Vector2d(1.4083, 0.9318) - Eigen::Vector2d(1.5, 1.0);
    const double d_own = std::sqrt(e.dot(r.P.ldlt().solve(e)));
    const double d_thesis = std::sqrt(e_thesis.dot(r.P.ldlt().solve(e_thesis)));
    std::printf("  Mahalanobis distance from truth: ours %.2f, thesis' %.2f\n", d_own, d_thesis);
    EXPECT_LT(d_own, 4.0);
    EXPECT_NEAR(r.w(0), 1.5, 0.15);
    EXPECT_NEAR(r.w(1), 1.0, 0.15);
    max_d_thesis = std::max(max_d_thesis, d_thesis);
    sum_abs0 += std::abs(r.w(0) - 1.5);
    sum_abs1 += std::abs(r.w(1) - 1.0);
  }
  // Not exact: noticeably off the truth, of the order of the thesis' bias.
  EXPECT_GT(sum_abs0 / seeds, 1e-3);
  EXPECT_GT(sum_abs1 / seeds, 1e-3);
  EXPECT_GT(max_d_thesis, 3.0);  // thesis' bias is beyond what the noise explains here
}

TEST(UkfParameterExample, EulerParameterMapReproducesThesisBias) {
  // The thesis' (1.4083, 0.9318) is reproduced when g is a forward-Euler
  // one-step prediction at a 50 ms sample period: the UKF then fits the
  // discretisation error, w is biased low with or without noise (seen:
  // (1.429, 0.962) noiseless, ≈ (1.41, 0.95) noisy). With an exact (RK4)
  // prediction at the same period the noiseless estimate is exact.
  const ParamRun exact = runParameterExample(false, 1, 0.05, MapKind::Rk4);
  const ParamRun euler = runParameterExample(false, 1, 0.05, MapKind::Euler);
  const ParamRun euler_noisy = runParameterExample(true, 105, 0.05, MapKind::Euler);
  std::printf(
      "dt 50 ms: RK4 map w = [%.4f, %.4f]; Euler map w = [%.4f, %.4f], noisy [%.4f, %.4f]\n",
      exact.w(0), exact.w(1), euler.w(0), euler.w(1), euler_noisy.w(0), euler_noisy.w(1));
  EXPECT_NEAR(exact.w(0), 1.5, 1e-3);
  EXPECT_NEAR(exact.w(1), 1.0, 1e-3);
  EXPECT_NEAR(euler.w(0), 1.4083, 0.03);
  EXPECT_NEAR(euler.w(1), 0.9318, 0.04);
  EXPECT_NEAR(euler_noisy.w(0), 1.4083, 0.05);
  EXPECT_NEAR(euler_noisy.w(1), 0.9318, 0.05);
}

// Static map y = w1 x1 + w2 x2 + n with random regressors; w jumps at k = 500.
double errorAfterJump(double forgetting) {
  const ParameterMapFn g = [](const Eigen::VectorXd& x, const Eigen::VectorXd& w) {
    return Eigen::VectorXd::Constant(1, w.dot(x));
  };
  UkfParameterConfig cfg;
  cfg.forgetting = forgetting;
  UkfParameterEstimator est(g, Eigen::Vector2d::Zero(), Eigen::Matrix2d::Identity() * 10.0,
                            Eigen::MatrixXd::Constant(1, 1, 1e-4), cfg);
  core::Rng rng(5);
  for (int k = 0; k < 600; ++k) {
    const Eigen::Vector2d w = k < 500 ? Eigen::Vector2d(1.5, 1.0) : Eigen::Vector2d(2.0, 0.5);
    const Eigen::Vector2d x(rng.normal(), rng.normal());
    est.update(x, Eigen::VectorXd::Constant(1, w.dot(x) + rng.normal(0.0, 1e-2)));
  }
  return (est.parameters() - Eigen::Vector2d(2.0, 0.5)).norm();
}

TEST(UkfParameterEstimator, ForgettingFactorTracksAParameterJump) {
  // §3.4: R_v = (λ⁻¹ − 1) P_w lets the estimate follow changes of w.
  const double err_forget = errorAfterJump(0.97), err_none = errorAfterJump(1.0);
  std::printf("100 samples after a jump of w: error %.4f with lambda 0.97, %.4f with lambda 1\n",
              err_forget, err_none);
  // λ = 0.97 adapts at ≈ 3 % a sample (seen 0.040 of the 0.71 jump left
  // after 100 samples); λ = 1 has to outweigh 500 samples of the old w (0.61).
  EXPECT_LT(err_forget, 0.06);
  EXPECT_GT(err_none, 10.0 * err_forget);
}

TEST(UkfParameterEstimator, VarianceCapStopsForgettingWindup) {
  const ParameterMapFn g = [](const Eigen::VectorXd& x, const Eigen::VectorXd& w) {
    return Eigen::VectorXd::Constant(1, w.dot(x));
  };
  UkfParameterConfig cfg;
  cfg.forgetting = 0.9;
  cfg.max_variance = Eigen::Vector2d(5.0, 5.0);
  UkfParameterEstimator est(g, Eigen::Vector2d::Zero(), Eigen::Matrix2d::Identity(),
                            Eigen::MatrixXd::Constant(1, 1, 1e-4), cfg);
  for (int k = 0; k < 200; ++k)
    est.update(Eigen::Vector2d::Zero(), Eigen::VectorXd::Zero(1));  // no excitation
  EXPECT_GT(est.covariance()(0, 0), 4.0);
  EXPECT_LT(est.covariance()(0, 0), 5.0 / 0.9 + 1e-9);
}

struct DualRun {
  Eigen::VectorXd w;
  double max_x_err_late = 0.0;
  bool finite = true;
};

DualRun runDual316(bool noise_includes_state) {
  const double dt = 0.01;
  DualUkfModel m;
  m.f = [dt](const Eigen::VectorXd& x, const Eigen::VectorXd& u, const Eigen::VectorXd& w) {
    return rk4Step([&](const Eigen::VectorXd& s) { return test::sys316(s, w, u(0)); }, x, dt);
  };
  m.h = [](const Eigen::VectorXd& x, const Eigen::VectorXd&, const Eigen::VectorXd&) {
    return Eigen::VectorXd::Constant(1, 10.0 * x(0));
  };
  DualUkfConfig cfg;
  cfg.Rv_x = Eigen::Matrix2d::Identity() * 1e-9;
  cfg.Rn = Eigen::MatrixXd::Constant(1, 1, kNoiseVar);
  cfg.parameter_noise_includes_state = noise_includes_state;
  Eigen::VectorXd x(2);
  x << 0.1, 0.0;
  DualUkf dual(m, Eigen::VectorXd::Zero(2), Eigen::Matrix2d::Identity() * 0.01,
               Eigen::Vector2d(0.1, 0.1), Eigen::Matrix2d::Identity() * 50.0, cfg);
  core::Rng rng(77);
  const Eigen::Vector2d w_true(1.5, 1.0);
  DualRun r;
  for (int k = 0; k < 2000; ++k) {
    const double u = test::law316(x);
    x = test::plantStep([&](const Eigen::VectorXd& s) { return test::sys316(s, w_true, u); }, x, dt,
                        10);
    const double y = 10.0 * x(0) + rng.normal(0.0, std::sqrt(kNoiseVar));
    try {
      dual.step(Eigen::VectorXd::Constant(1, u), Eigen::VectorXd::Constant(1, y));
    } catch (const core::Error&) {
      r.finite = false;
      break;
    }
    if (k * dt > 5.0)
      r.max_x_err_late = std::max(r.max_x_err_late, (dual.state() - x).cwiseAbs().maxCoeff());
  }
  r.w = dual.parameters();
  return r;
}

TEST(DualUkfExample, EstimatesStateAndParametersOfSystem316FromTheOutput) {
  // The dual UKF (§4.4.3) on (3.16) with only y = 10 x1 measured: the state
  // filter uses ŵ, the parameter filter uses x̂ (§3.4.1 instead gives the
  // parameter filter the true state). x̂0 = [0, 0], P_x0 = 0.01 I, ŵ0 = [0.1, 0.1],
  // P_w0 = 50 I. As printed (R_n only in the parameter filter) the parameter
  // filter explains the state filter's errors by w and runs away (seen:
  // w ≈ (−7.6, −6.6)); with the state's output uncertainty added to its
  // noise it converges (seen: (1.503, 1.006)).
  const DualRun printed = runDual316(false);
  const DualRun aware = runDual316(true);
  std::printf(
      "dual UKF on 3.16: as printed w = [%.4f, %.4f]; state-aware w = [%.4f, %.4f], max x error "
      "(t>5) %.1e\n",
      printed.w(0), printed.w(1), aware.w(0), aware.w(1), aware.max_x_err_late);
  ASSERT_TRUE(aware.finite);
  EXPECT_NEAR(aware.w(0), 1.5, 0.05);
  EXPECT_NEAR(aware.w(1), 1.0, 0.05);
  EXPECT_LT(aware.max_x_err_late, 2e-3);
  EXPECT_TRUE(!printed.finite || (printed.w - Eigen::Vector2d(1.5, 1.0)).norm() > 1.0);
}

}  // namespace
}  // namespace visform::estimation
