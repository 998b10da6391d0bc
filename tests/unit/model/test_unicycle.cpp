#include <cmath>

#include <gtest/gtest.h>

#include "visform/core/angles.hpp"
#include "visform/model/unicycle.hpp"

using namespace visform::model;
using visform::core::kPi;

TEST(Unicycle, StraightLineAtConstantSpeed) {
  UnicycleState s{1, 2, kPi / 4, 1.0, 0.0};
  for (int i = 0; i < 100; ++i) s = rk4Step(s, 0, 0, 0.01, {});
  EXPECT_NEAR(s.x, 1 + std::cos(kPi / 4), 1e-12);
  EXPECT_NEAR(s.y, 2 + std::sin(kPi / 4), 1e-12);
  EXPECT_NEAR(s.theta, kPi / 4, 1e-12);
}

TEST(Unicycle, CircleMatchesClosedForm) {
  // v = 1, w = 0.3: circle of radius 1/0.3 about (0, 1/0.3).
  UnicycleState s{0, 0, 0, 1.0, 0.3};
  const double t = 10.0, r = 1.0 / 0.3;
  for (int i = 0; i < 1000; ++i) s = rk4Step(s, 0, 0, 0.01, {});
  EXPECT_NEAR(s.x, r * std::sin(0.3 * t), 1e-9);
  EXPECT_NEAR(s.y, r * (1 - std::cos(0.3 * t)), 1e-9);
  EXPECT_NEAR(s.theta, visform::core::wrapAngle(0.3 * t), 1e-12);
}

TEST(Unicycle, ForceAndTorqueIntegrateVelocities) {
  UnicycleState s{0, 0, 0, 0.0, 0.0};
  for (int i = 0; i < 50; ++i) s = rk4Step(s, 0.5, -0.2, 0.01, {});
  EXPECT_NEAR(s.v, 0.25, 1e-12);
  EXPECT_NEAR(s.w, -0.1, 1e-12);
  // theta = -0.1 t^2 / 2 at t = 0.5 (T = -0.2): -0.025
  EXPECT_NEAR(s.theta, -0.025, 1e-12);
}

TEST(Unicycle, VelocitiesSaturateAtLimits) {
  const SpeedLimits lim{1.6, 3.0};
  UnicycleState s{0, 0, 0, 1.5, -2.9};
  for (int i = 0; i < 100; ++i) s = rk4Step(s, 10.0, -20.0, 0.01, lim);
  EXPECT_DOUBLE_EQ(s.v, 1.6);
  EXPECT_DOUBLE_EQ(s.w, -3.0);
  // At the limit a pushing input does nothing, a releasing one acts.
  EXPECT_EQ(unicycleDerivative(s, 1.0, -1.0, lim).v, 0.0);
  EXPECT_EQ(unicycleDerivative(s, -1.0, 1.0, lim).v, -1.0);
  EXPECT_EQ(unicycleDerivative(s, -1.0, 1.0, lim).w, 1.0);
}

TEST(Unicycle, ThetaStaysWrapped) {
  UnicycleState s{0, 0, 3.0, 0.0, 2.0};
  for (int i = 0; i < 100; ++i) s = rk4Step(s, 0, 0, 0.01, {});
  EXPECT_GT(s.theta, -kPi);
  EXPECT_LE(s.theta, kPi);
  EXPECT_NEAR(s.theta, visform::core::wrapAngle(5.0), 1e-12);
}
