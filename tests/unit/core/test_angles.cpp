#include <cmath>

#include <gtest/gtest.h>

#include "visform/core/angles.hpp"

using namespace visform::core;

TEST(Angles, WrapIsHalfOpenAtPi) {
  EXPECT_DOUBLE_EQ(wrapAngle(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrapAngle(-kPi), kPi);
  EXPECT_NEAR(wrapAngle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrapAngle(0.5 + 20 * kPi), 0.5, 1e-9);
  EXPECT_NEAR(wrapAngle(-0.5 - 20 * kPi), -0.5, 1e-9);
}

TEST(Angles, WrapStaysInRangeAndPreservesDirection) {
  for (double a = -50.0; a < 50.0; a += 0.173) {
    const double w = wrapAngle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    EXPECT_NEAR(std::cos(w), std::cos(a), 1e-9);
    EXPECT_NEAR(std::sin(w), std::sin(a), 1e-9);
  }
}

TEST(Angles, DiffIsShortestWay) {
  EXPECT_NEAR(angleDiff(kPi - 0.1, -kPi + 0.1), -0.2, 1e-12);
  EXPECT_NEAR(rad2deg(deg2rad(37.0)), 37.0, 1e-12);
}
