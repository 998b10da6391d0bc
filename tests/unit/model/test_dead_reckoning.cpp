#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "visform/model/dead_reckoning.hpp"

namespace visform::model {
namespace {

TEST(DeadReckoning, AStraightRunEndsWhereVTimesTAlongTheHeadingSays) {
  DeadReckoning dr({1.0, 2.0, std::numbers::pi / 2});
  for (int i = 0; i < 100; ++i) dr.advance(0.5, 0.0, 0.01);
  EXPECT_NEAR(dr.pose().x, 1.0, 1e-12);
  EXPECT_NEAR(dr.pose().y, 2.5, 1e-12);
  EXPECT_NEAR(dr.pose().theta, std::numbers::pi / 2, 1e-12);
}

// A full circle of radius v/omega at any step size: each step is the exact arc.
TEST(DeadReckoning, AConstantTurnClosesItsCircleAtAnyStep) {
  for (double dt : {0.001, 0.05, 0.3}) {
    DeadReckoning dr;
    const double omega = 0.8, v = 0.4;
    const int steps = 2 * static_cast<int>(std::lround(std::numbers::pi / omega / dt));  // even
    const double step = 2 * std::numbers::pi / omega / steps;
    for (int i = 0; i < steps / 2; ++i) dr.advance(v, omega, step);
    // Halfway: the far side of the circle, 2 v/omega to the left, heading back.
    EXPECT_NEAR(dr.pose().x, 0.0, 1e-9) << dt;
    EXPECT_NEAR(dr.pose().y, 2 * v / omega, 1e-9) << dt;
    for (int i = steps / 2; i < steps; ++i) dr.advance(v, omega, step);
    EXPECT_NEAR(dr.pose().x, 0.0, 1e-9) << dt;
    EXPECT_NEAR(dr.pose().y, 0.0, 1e-9) << dt;
  }
}

TEST(DeadReckoning, IgnoresRatesThatAreNotNumbers) {
  DeadReckoning dr({0.5, 0.5, 0.1});
  dr.advance(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.01);
  dr.advance(1.0, std::numeric_limits<double>::infinity(), 0.01);
  dr.advance(1.0, 0.0, -0.01);
  EXPECT_DOUBLE_EQ(dr.pose().x, 0.5);
  EXPECT_DOUBLE_EQ(dr.pose().y, 0.5);
  EXPECT_DOUBLE_EQ(dr.pose().theta, 0.1);
}

}  // namespace
}  // namespace visform::model
