#include <cmath>

#include <gtest/gtest.h>

#include "visform/control/relative_estimator.hpp"
#include "visform/core/angles.hpp"

using namespace visform::control;
using visform::core::kPi;

namespace {

// A smooth relative motion: ell, alpha, theta and their rates at t.
struct Motion {
  double ell(double t) const { return 2.0 + 0.5 * std::sin(t); }
  double alpha(double t) const { return 0.4 * std::sin(1.3 * t); }
  double theta(double t) const { return visform::core::wrapAngle(3.0 + 0.8 * t); }  // wraps
  double ellDot(double t) const { return 0.5 * std::cos(t); }
  double alphaDot(double t) const { return 0.52 * std::cos(1.3 * t); }
  double thetaDot(double) const { return 0.8; }
};

LeaderView viewAt(const Motion& m, double t) {
  LeaderView v;
  v.valid = true;
  v.ell = m.ell(t);
  v.alpha = m.alpha(t);
  v.theta = m.theta(t);
  return v;
}

// Max rate error over [1 s, 5 s] with a measurement every `every` periods of 10 ms.
double maxRateError(double eps, int every, bool mark_fresh) {
  Motion m;
  RelativeEstimator est({2.0, 1.0}, eps, 10.0);
  LeaderView held;
  double err = 0;
  for (int k = 0; k < 500; ++k) {
    const double t = 0.01 * k;
    const bool fresh = k % every == 0;
    if (fresh) held = viewAt(m, t);
    est.update(held, mark_fresh ? fresh : true, 0.01, Eigen::Vector3d::Zero());
    if (t < 1.0) continue;
    const auto r = est.estimate().rates;
    err = std::max({err, std::abs(r.ell_dot - m.ellDot(t)), std::abs(r.alpha_dot - m.alphaDot(t)),
                    std::abs(r.theta_dot - m.thetaDot(t))});
  }
  return err;
}

}  // namespace

TEST(RelativeEstimator, RatesFromFreshSamples) {
  EXPECT_LT(maxRateError(0.001, 1, true), 0.01);  // dead-beat limit: half a period of lag
  EXPECT_LT(maxRateError(0.01, 1, true), 0.03);
}

TEST(RelativeEstimator, HeldCameraSamplesArePredictedNotRefitted) {
  // 30 ms camera, 10 ms control: marked as held, the observer predicts between
  // samples and keeps the rates (theta wraps through ±pi on the way).
  EXPECT_LT(maxRateError(0.01, 3, true), 0.05);
  // The trap: the same held values passed as fresh make a small-eps observer
  // re-converge to each held value; its rates then swing far from the truth.
  EXPECT_GT(maxRateError(0.001, 3, false), 0.5);
}

TEST(RelativeEstimator, PredictsThroughLossAndReinitialisesOnReacquire) {
  Motion m;
  RelativeEstimator est({2.0, 1.0}, 0.01, 10.0);
  for (int k = 0; k <= 100; ++k) est.update(viewAt(m, 0.01 * k), true, 0.01, Eigen::Vector3d::Zero());
  ASSERT_TRUE(est.tracking());
  LeaderView lost;  // valid = false
  for (int k = 101; k <= 120; ++k) est.update(lost, true, 0.01, Eigen::Vector3d::Zero());
  EXPECT_FALSE(est.tracking());
  // 0.2 s of prediction extrapolates ell with its rate (error ~ ell'' t^2 / 2).
  EXPECT_NEAR(est.estimate().x.ell, m.ell(1.2), 0.02);
  // Reacquired far from the prediction: the estimate restarts at the measurement.
  LeaderView back = viewAt(m, 1.21);
  back.ell += 1.0;
  est.update(back, true, 0.01, Eigen::Vector3d::Zero());
  EXPECT_TRUE(est.tracking());
  EXPECT_DOUBLE_EQ(est.estimate().x.ell, back.ell);
  EXPECT_DOUBLE_EQ(est.estimate().rates.ell_dot, 0.0);
}

TEST(RelativeEstimator, KnownAccelerationRemovesLag) {
  // ell = t^2 (ell'' = 2): with the known acceleration the rate has no lag even
  // for a slow observer (eq 5.44's model term).
  for (bool with_model : {false, true}) {
    RelativeEstimator est({2.0, 1.0}, 0.1, 100.0);
    double err = 0;
    for (int k = 0; k < 300; ++k) {
      const double t = 0.01 * k;
      LeaderView v;
      v.valid = true;
      v.ell = 1.0 + t * t;
      est.update(v, true, 0.01, Eigen::Vector3d(with_model ? 2.0 : 0.0, 0, 0));
      if (t > 2.0) err = std::max(err, std::abs(est.estimate().rates.ell_dot - 2 * t));
    }
    if (with_model) {
      EXPECT_LT(err, 1e-3);
    } else {
      EXPECT_GT(err, 0.1);  // steady lag 2 alpha1 eps / alpha2 = 0.4
    }
  }
}
