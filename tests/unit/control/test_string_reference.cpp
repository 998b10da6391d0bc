// The string-stable reference (libs/control/string_reference.hpp): its
// heading filter has no lag on a steady turn, keeps T Tw w' while the turn
// rate changes, scales with the lever arm over the speed, and — the point of
// it — gives each chain link a gain |1 − a s H(s)| near 1 where the rigid
// spec's |1 − a s| grows without bound (measured here on the discrete filter
// itself with sinusoidal leader headings).

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "visform/control/string_reference.hpp"
#include "visform/core/angles.hpp"

using namespace visform::control;

namespace {

constexpr double kDt = 0.01;

StringConfig config() {
  StringConfig c;
  c.on = true;
  return c;
}

visform::estimation::HighGainObserverConfig hgo() { return {{2.0, 1.0}, 0.1, 1, {10.0}}; }

}  // namespace

TEST(StringReference, TimeConstantsScaleWithLeverOverSpeed) {
  StringConfig c = config();
  StringReference r(c, 1.2, 0.0, hgo());  // L = 1.2 m
  EXPECT_NEAR(r.headingLag(0.6), c.heading_lag * 1.2 / 0.6, 1e-12);
  EXPECT_NEAR(r.turnLag(0.6), c.turn_lag * 1.2 / 0.6, 1e-12);
  EXPECT_NEAR(r.headingLag(0.0), c.heading_lag * 1.2 / c.v_floor, 1e-12);  // standing: v_floor
  EXPECT_NEAR(r.headingLag(-0.6), r.headingLag(0.6), 1e-12);               // backing up alike
  StringReference abreast(c, 1.2, visform::core::kPi / 2, hgo());  // no lever arm: min_lag
  EXPECT_NEAR(abreast.headingLag(1.0), c.min_lag, 1e-12);
}

TEST(StringReference, NoLagOnASteadyTurn) {
  StringReference r(config(), 1.0, 0.3, hgo());
  const double w = 0.2, v = 0.8;
  ShapedSpec s;
  for (int n = 0; n <= 6000; ++n) {  // 60 s; Tw = 3 * 1.0 cos(0.3) / 0.8 = 3.6 s
    const double t = n * kDt;
    // Measured every third period (30 ms frames), the turn rate from the observer.
    s = r.update(n % 3 == 0 ? std::optional<double>(visform::core::wrapAngle(w * t)) : std::nullopt,
                 std::nullopt, v, kDt);  // wraps through +-pi
  }
  EXPECT_NEAR(s.delta, 0.0, 1e-4);
  EXPECT_NEAR(r.omegaBar(), w, 1e-4);
  EXPECT_NEAR(s.s_d(1), 0.3, 1e-4);      // alpha_d held
  EXPECT_NEAR(s.s_d_dot(1), 0.0, 1e-4);  // and still
}

TEST(StringReference, KeepsTTwTimesTheTurnAcceleration) {
  StringConfig c = config();
  const double L = 1.0, v = 1.0, wdot = 0.01;
  StringReference r(c, L, 0.0, hgo());
  ShapedSpec s;
  for (int n = 0; n <= 8000; ++n) {
    const double t = n * kDt;
    s = r.update(0.5 * wdot * t * t, wdot * t, v, kDt);
  }
  const double T = c.heading_lag * L / v, Tw = c.turn_lag * L / v;
  EXPECT_NEAR(s.delta, T * Tw * wdot, 0.02 * T * Tw * wdot);
  EXPECT_NEAR(s.s_d(1), -T * Tw * wdot, 0.02 * T * Tw * wdot);
}

TEST(StringReference, HeadwayStretchesTheSpacingWhileTheSpeedChanges) {
  StringConfig c = config();
  StringReference r(c, 1.0, 0.0, hgo());
  ShapedSpec s;
  for (int n = 0; n < 100; ++n) s = r.update(0.0, 0.0, 0.5, kDt);
  EXPECT_NEAR(s.s_d(0), 1.0, 1e-12);
  s = r.update(0.0, 0.0, 1.0, kDt);  // a step of 0.5 m/s
  EXPECT_NEAR(s.s_d(0), 1.0 + c.headway * 0.5, 0.01 * c.headway);
  EXPECT_LT(s.s_d_dot(0), 0.0);  // relaxing
  for (int n = 0; n < std::lround(c.speed_memory / kDt); ++n) s = r.update(0.0, 0.0, 1.0, kDt);
  EXPECT_NEAR(s.s_d(0) - 1.0, c.headway * 0.5 * std::exp(-1.0), 0.02 * c.headway);  // one Tv later
}

// The derivation's claim, measured on the discrete filter: the lateral gain of
// a link, |Y_{k+1} / Y_k| = |1 − a s H(s)| (d = 0, exact tracking), with the
// leader's heading theta = (s / v) Y a sinusoid. The rigid spec (H = 1) has
// |1 − a j w| = sqrt(1 + a^2 w^2).
TEST(StringReference, LinkGainStaysNearOneWhereTheRigidSpecAmplifies) {
  const double L = 1.04, v = 0.5, a = L / v;
  double worst = 0.0;
  for (double wa : {0.1, 0.2, 0.35, 0.5, 1.0, 2.0, 5.0, 10.0}) {
    const double w = wa / a;
    StringReference r(config(), L, 0.0, hgo());
    // Y = sin(w t): theta = (w / v) cos(w t); the follower's reference Y − L thetabar.
    // Past the start's transient (Tw = 6.2 s), then two periods.
    const double period = 2.0 * visform::core::kPi / w, from = 60.0 + period, T_end = from + 2.0 * period;
    double peak = 0.0;
    for (int n = 0; n * kDt < T_end; ++n) {
      const double t = n * kDt;
      const double theta = (w / v) * std::cos(w * t);
      const double omega = -(w * w / v) * std::sin(w * t);
      r.update(theta * 1e-3, omega * 1e-3, v, kDt);  // small: the linear regime
      if (t > from)
        peak = std::max(peak, std::abs(std::sin(w * t) - L * r.thetaBar() / 1e-3));
    }
    worst = std::max(worst, peak);
    EXPECT_LT(peak, 1.03) << "w a = " << wa;
    EXPECT_GT(std::sqrt(1.0 + wa * wa), peak) << "w a = " << wa;  // less than the rigid spec's
  }
  EXPECT_GT(worst, 0.5);  // the measurement saw a gain at all
}
