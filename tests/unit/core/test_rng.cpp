#include <cmath>

#include <gtest/gtest.h>

#include "visform/core/rng.hpp"

using visform::core::Rng;

TEST(Rng, SameSeedSameSequenceDifferentSeedDifferent) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 10; ++i) {
    const double x = a.normal();
    EXPECT_EQ(x, b.normal());
    EXPECT_NE(x, c.normal());
  }
}

TEST(Rng, ForkedStreamsAreIndependentAndReproducible) {
  Rng base(1);
  Rng s1 = base.fork(1), s1b = base.fork(1), s2 = base.fork(2);
  EXPECT_EQ(s1.uniform(), s1b.uniform());
  EXPECT_NE(s1.uniform(), s2.uniform());
}

TEST(Rng, NormalMomentsAreRight) {
  Rng r(3);
  const int n = 200000;
  double s = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal(1.0, 2.0);
    s += x;
    s2 += x * x;
  }
  const double mean = s / n, var = s2 / n - mean * mean;
  EXPECT_NEAR(mean, 1.0, 0.02);
  EXPECT_NEAR(var, 4.0, 0.05);
}

TEST(Rng, GaussianUsesCovariance) {
  Rng r(5);
  Eigen::MatrixXd cov(2, 2);
  cov << 1.0, 0.8, 0.8, 1.0;
  double sxy = 0;
  const int n = 50000;
  for (int i = 0; i < n; ++i) {
    auto x = r.gaussian(Eigen::VectorXd::Zero(2), cov);
    sxy += x[0] * x[1];
  }
  EXPECT_NEAR(sxy / n, 0.8, 0.03);
}
