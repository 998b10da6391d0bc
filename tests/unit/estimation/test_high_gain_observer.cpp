// High-gain observer: sampled-data gains, stability at any rate, derivative
// accuracy, the continuous-measurement limit, input term, saturation.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>

#include "visform/core/error.hpp"
#include "visform/estimation/high_gain_observer.hpp"

namespace visform::estimation {
namespace {

double spectralRadius(const Eigen::MatrixXd& m) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(m, false).eigenvalues().cwiseAbs().maxCoeff();
}

Eigen::MatrixXd errorMatrix(const HighGainObserver& hgo, double h) {
  const int r = hgo.order();
  Eigen::MatrixXd lc = Eigen::MatrixXd::Zero(r, r);
  lc.col(0) = hgo.sampledGain(h);
  return (Eigen::MatrixXd::Identity(r, r) - lc) * hgo.transition(h);
}

Eigen::VectorXd v1(double a) { return Eigen::VectorXd::Constant(1, a); }

TEST(HighGainObserver, ContinuousGainsAreAlphaOverEpsPowers) {
  HighGainObserver hgo({2.0, 1.0}, 0.01);
  const Eigen::VectorXd h = hgo.continuousGain();
  EXPECT_DOUBLE_EQ(h(0), 2.0 / 0.01);
  EXPECT_DOUBLE_EQ(h(1), 1.0 / (0.01 * 0.01));  // α2/ε², not α1/ε² as printed in eq 3.18
}

TEST(HighGainObserver, SampledGainTendsToContinuousGainTimesH) {
  for (const std::vector<double>& alpha :
       {std::vector<double>{2.0, 1.0}, std::vector<double>{3.0, 3.0, 1.0}}) {
    HighGainObserver hgo(alpha, 0.1);
    const double h = 1e-6;
    const Eigen::VectorXd l = hgo.sampledGain(h) / h;
    const Eigen::VectorXd hc = hgo.continuousGain();
    for (int i = 0; i < hgo.order(); ++i) EXPECT_NEAR(l(i) / hc(i), 1.0, 1e-4) << "gain " << i;
  }
}

TEST(HighGainObserver, ErrorMatrixHasSampledContinuousPoles) {
  // eig((I − L e1ᵀ) e^{Ah}) = exp(p_i h/ε); for α = (2, 1), p = −1 (double).
  for (double eps : {0.1, 0.01, 0.001}) {
    for (double h : {0.001, 0.01, 0.03}) {
      HighGainObserver hgo({2.0, 1.0}, eps);
      const Eigen::MatrixXd e = errorMatrix(hgo, h);
      // Double root: trace = 2z, det = z².
      const double z = std::exp(-h / eps);
      EXPECT_NEAR(e.trace(), 2.0 * z, 1e-9) << eps << " " << h;
      EXPECT_NEAR(e.determinant(), z * z, 1e-9) << eps << " " << h;
    }
  }
  // Third order, distinct real roots −1, −2, −3: s³ + 6s² + 11s + 6.
  HighGainObserver hgo3({6.0, 11.0, 6.0}, 0.02);
  const double h = 0.01;
  Eigen::VectorXcd ev =
      Eigen::EigenSolver<Eigen::MatrixXd>(errorMatrix(hgo3, h), false).eigenvalues();
  std::vector<double> got;
  for (int i = 0; i < 3; ++i) got.push_back(ev(i).real());
  std::sort(got.begin(), got.end());
  EXPECT_NEAR(got[0], std::exp(-3 * h / 0.02), 1e-8);
  EXPECT_NEAR(got[1], std::exp(-2 * h / 0.02), 1e-8);
  EXPECT_NEAR(got[2], std::exp(-1 * h / 0.02), 1e-8);
}

TEST(HighGainObserver, StableForEveryEpsAtCameraRatesWhereEulerIsNot) {
  for (double eps : {0.1, 0.01, 0.001}) {
    for (double h : {0.01, 0.03}) {
      HighGainObserver hgo({2.0, 1.0}, eps);
      EXPECT_LT(spectralRadius(errorMatrix(hgo, h)), 1.0) << eps << " " << h;
    }
  }
  // Forward Euler of the continuous HGO at 10 ms and ε = 0.001: error matrix
  // I + h (A − H C) has spectral radius ≫ 1.
  HighGainObserver hgo({2.0, 1.0}, 0.001);
  const Eigen::VectorXd hc = hgo.continuousGain();
  Eigen::Matrix2d ac;
  ac << -hc(0), 1.0, -hc(1), 0.0;
  const double h = 0.01;
  EXPECT_GT(spectralRadius(Eigen::Matrix2d::Identity() + h * ac), 5.0);  // = 9

  // And in simulation: Euler blows up within a second, the sampled HGO does not.
  Eigen::Vector2d xe(0.0, 0.0);
  hgo.reset(v1(0.0));
  double max_sampled = 0.0;
  for (int k = 1; k <= 100; ++k) {
    const double t = k * h;
    const double y = 1.0 + std::sin(t);
    xe = (xe + h * (Eigen::Vector2d(xe(1), 0.0) + hc * (y - xe(0)))).eval();
    hgo.step(h, v1(y));
    max_sampled = std::max(max_sampled, hgo.rawEstimate().cwiseAbs().maxCoeff());
  }
  EXPECT_GT(xe.cwiseAbs().maxCoeff(), 1e10);
  EXPECT_LT(max_sampled, 200.0);  // a dead-beat-like first step (1/h), then bounded
  EXPECT_NEAR(hgo.rawEstimate()(0, 1), std::cos(1.0), 0.02);
}

// Max derivative error on y = A sin(w t) after a transient, sampled at h.
double sinusoidDerivativeError(double eps, double h, double* max_abs = nullptr) {
  const double amp = 0.5, w = 2.0;
  HighGainObserver hgo({2.0, 1.0}, eps);
  hgo.reset(v1(0.3));  // wrong initial value and zero rate
  double err = 0.0, peak = 0.0;
  const int n = static_cast<int>(std::round(10.0 / h));
  for (int k = 1; k <= n; ++k) {
    const double t = k * h;
    hgo.step(h, v1(amp * std::sin(w * t)));
    peak = std::max(peak, std::abs(hgo.rawEstimate()(0, 1)));
    if (t > 2.0) err = std::max(err, std::abs(hgo.estimate()(0, 1) - amp * w * std::cos(w * t)));
  }
  if (max_abs) *max_abs = peak;
  return err;
}

TEST(HighGainObserver, SampledStableAndAccurateOnSinusoid) {
  // Rate amplitude is 1.0; stable for all ε at 10 and 30 ms.
  for (double eps : {0.1, 0.01, 0.001}) {
    for (double h : {0.01, 0.03}) {
      const double err = sinusoidDerivativeError(eps, h);
      EXPECT_LT(err, 0.5) << "eps " << eps << " h " << h;
    }
  }
  // ε = 0.01 at the camera/control rates estimates the rate well: the error is
  // the HGO's lag ε (α1/α2) |ÿ| ≤ 0.01 · 2 · 2 = 0.04 (seen: 0.033 at 10 ms,
  // 0.036 at 30 ms), i.e. < 4 % of the rate amplitude.
  EXPECT_LT(sinusoidDerivativeError(0.01, 0.01), 0.04);
  EXPECT_LT(sinusoidDerivativeError(0.01, 0.03), 0.04);
  // Smaller ε: smaller lag, bounded below by the sampling (≈ h |ÿ| / 2).
  EXPECT_LT(sinusoidDerivativeError(0.001, 0.01), 0.015);
}

TEST(HighGainObserver, ContinuousModeReproducesSmallEps) {
  // ε = 0.001 corrected at every 0.1 ms sub-step (continuous measurement):
  // the rate error is O(ε) as for the continuous HGO.
  const double eps = 0.001, h = 1e-4, w = 2.0;
  HighGainObserver hgo({2.0, 1.0}, eps);
  hgo.reset(v1(0.0));
  double err = 0.0;
  for (int k = 1; k <= 20000; ++k) {
    const double t = k * h;
    hgo.step(h, v1(std::sin(w * t)));
    if (t > 0.05) err = std::max(err, std::abs(hgo.estimate()(0, 1) - w * std::cos(w * t)));
  }
  // Steady-state lag of the continuous HGO: |ẏ − ŷ'| ≈ ε α1/α2 |ÿ| ≤ 2 ε w² = 0.008.
  EXPECT_LT(err, 0.01);
  EXPECT_GT(err, 1e-4);  // and it is not exact: the observer does not know ÿ
}

TEST(HighGainObserver, KnownInputMakesEstimateExact) {
  // y = t³/6 has y''' = 1: with φ0 = 1 supplied, a third-order HGO tracks
  // (y, ẏ, ÿ) with vanishing error; without it, it lags.
  for (bool with_input : {true, false}) {
    HighGainObserver hgo({3.0, 3.0, 1.0}, 0.05);
    hgo.reset(v1(0.0));
    const double h = 0.03;
    for (int k = 1; k <= 200; ++k) {
      const double t = k * h;
      hgo.step(h, v1(t * t * t / 6.0), v1(with_input ? 1.0 : 0.0));
    }
    const double t = 200 * h;
    const Eigen::MatrixXd e = hgo.estimate();
    if (with_input) {
      EXPECT_NEAR(e(0, 1), t * t / 2.0, 1e-8);
      EXPECT_NEAR(e(0, 2), t, 1e-8);
    } else {
      EXPECT_GT(std::abs(e(0, 2) - t), 0.01);
    }
  }
}

TEST(HighGainObserver, PredictsBetweenMeasurementsAndUsesElapsedTime) {
  // Control at 10 ms, camera every 30 ms: three predicts, one correct, equals
  // one 30 ms step.
  HighGainObserver a({2.0, 1.0}, 0.02, 2), b({2.0, 1.0}, 0.02, 2);
  a.reset(Eigen::Vector2d(0.0, 1.0));
  b.reset(Eigen::Vector2d(0.0, 1.0));
  for (int k = 1; k <= 50; ++k) {
    const double t = 0.03 * k;
    const Eigen::Vector2d y(std::sin(t), std::cos(3 * t));
    for (int i = 0; i < 3; ++i) a.predict(0.01);
    EXPECT_NEAR(a.timeSinceMeasurement(), 0.03, 1e-12);
    a.correct(y);
    b.step(0.03, y);
  }
  EXPECT_LT((a.rawEstimate() - b.rawEstimate()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(a.estimate()(1, 1), -3.0 * std::sin(3 * 1.5), 0.3);
}

TEST(HighGainObserver, SaturationBoundsPeakingAndSmallerEpsPeaksHigher) {
  // Step from 0 to 1 in y: the rate estimate peaks ~ 1/ε.
  double peak[2];
  const double eps_values[2] = {0.1, 0.01};
  for (int i = 0; i < 2; ++i) {
    HighGainObserver hgo({2.0, 1.0}, eps_values[i], 1, 2.0);
    hgo.reset(v1(0.0));
    peak[i] = 0.0;
    for (int k = 1; k <= 2000; ++k) {
      hgo.step(1e-4, v1(1.0));
      peak[i] = std::max(peak[i], std::abs(hgo.rawEstimate()(0, 1)));
      EXPECT_LE(std::abs(hgo.estimate()(0, 1)), 2.0);
    }
  }
  EXPECT_GT(peak[1], 5.0 * peak[0]);
  EXPECT_GT(peak[1], 2.0);  // the raw state does exceed the bound
}

TEST(HighGainObserver, FirstCorrectInitialisesAndBadInputsThrow) {
  HighGainObserver hgo({2.0, 1.0}, 0.01, 2);
  EXPECT_FALSE(hgo.initialized());
  hgo.predict(0.01);
  hgo.correct(Eigen::Vector2d(1.0, 2.0));
  EXPECT_TRUE(hgo.initialized());
  EXPECT_DOUBLE_EQ(hgo.estimate()(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(hgo.estimate()(1, 1), 0.0);
  EXPECT_THROW(hgo.correct(v1(1.0)), core::InputError);
  EXPECT_THROW(hgo.predict(-1.0), core::InputError);
  EXPECT_THROW(HighGainObserver({-1.0, 1.0}, 0.01), core::InputError);  // not Hurwitz
  EXPECT_THROW(HighGainObserver({2.0, 1.0}, 0.0), core::InputError);
}

}  // namespace
}  // namespace visform::estimation
