#include <cmath>

#include <gtest/gtest.h>

#include "visform/control/backstepping.hpp"

using namespace visform::control;

// eq 5.54 with the extended observer (5.55): omega of the plant omega' = T
// follows a moving omega_d.
TEST(Backstepping, OmegaTracksMovingOmegaD) {
  LawConfig cfg;
  Backstepping bs(cfg);
  double w = 0.0, err = 0.0;
  const double dt = 0.01;
  for (int k = 0; k < 500; ++k) {
    const double t = k * dt;
    const double wd = std::sin(2 * t);
    const double T = bs.torque(wd, w, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(),
                               Eigen::Vector2d::Zero(), dt);
    w += dt * T;
    if (t > 1.0) err = std::max(err, std::abs(w - std::sin(2 * (t + dt))));
  }
  EXPECT_LT(err, 0.02);
  // The extended observer lags a little (eps = 0.05): omega_d' within 0.3 of the truth.
  EXPECT_NEAR(bs.omegaDDot(), 2 * std::cos(2 * 4.99), 0.3);
}

// The cross term r^T g_{*,2} (r = 2 B^T P z) vanishes at z = 0 and has the sign
// that cancels the coupling −g_{*,2} (omega − omega_d) in V'.
TEST(Backstepping, CrossTermUsesLyapunovWeights) {
  LawConfig cfg;
  Backstepping a(cfg), b(cfg);
  const Eigen::Vector2d e(0.1, -0.2), ed(0.3, 0.05), g(0.7, -0.4);
  const double t0 = a.torque(0.5, 0.5, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), g, 0.01);
  const double t1 = b.torque(0.5, 0.5, e, ed, g, 0.01);
  const double p12 = 1.0 / 50, p22 = 26.0 / 500;  // k = 5
  const double expected = 2 * ((p12 * e(0) + p22 * ed(0)) * g(0) + (p12 * e(1) + p22 * ed(1)) * g(1));
  EXPECT_NEAR(t1 - t0, expected, 1e-12);
}
