#include <cmath>

#include <gtest/gtest.h>

#include "plant_fixture.hpp"
#include "visform/model/first_order.hpp"
#include "visform/model/polar_state.hpp"

using namespace visform::model;
using namespace visform::model::testing;
using visform::core::kPi;
using visform::core::Pose2;
using visform::core::Rng;

TEST(PolarState, KnownGeometry) {
  // Leader 2 m ahead of a follower at the origin, both heading +x: ell = 2,
  // zeta = 0, alpha = 0 (pure trailing, Remark 5.2.2), theta = 0.
  auto s = leaderFollowerState({2, 0, 0}, {0, 0, 0}, 0.0);
  EXPECT_NEAR(s.ell, 2, 1e-12);
  EXPECT_NEAR(s.alpha, 0, 1e-12);
  EXPECT_NEAR(s.theta, 0, 1e-12);
  // Camera 0.1 ahead shortens ell.
  EXPECT_NEAR(leaderFollowerState({2, 0, 0}, {0, 0, 0}, 0.1).ell, 1.9, 1e-12);
  // Follower at (-2, -1) behind a leader at the origin (§5.5): zeta = atan2(1, 2),
  // alpha = zeta − 0; psi = pi + alpha is the printed bearing.
  auto f = leaderFollowerState({0, 0, 0}, {-2, -1, 0}, 0.0);
  EXPECT_NEAR(f.ell, std::sqrt(5.0), 1e-12);
  EXPECT_NEAR(f.alpha, std::atan2(1.0, 2.0), 1e-12);
  // Leader heading pi/2, follower heading 0: theta = pi/2, beta = alpha + theta.
  auto g = leaderFollowerState({0, 1, kPi / 2}, {0, 0, 0}, 0.0);
  EXPECT_NEAR(g.zeta, kPi / 2, 1e-12);
  EXPECT_NEAR(g.alpha, 0, 1e-12);
  EXPECT_NEAR(g.theta, kPi / 2, 1e-12);
  EXPECT_NEAR(g.beta, kPi / 2, 1e-12);
}

TEST(PolarState, BetaIsAlphaPlusThetaAndSpecPlacesFollower) {
  Rng rng(3);
  for (int n = 0; n < 200; ++n) {
    const Pose2 li{rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-kPi, kPi)};
    const Pose2 fk{rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-kPi, kPi)};
    const double d = n % 2 ? 0.1 : 0.0;
    auto s = leaderFollowerState(li, fk, d);
    EXPECT_NEAR(visform::core::angleDiff(s.beta, s.alpha + s.theta), 0, 1e-12);
    // Reconstruct the camera from (ell, alpha) and the leader pose.
    const double zeta = li.theta + s.alpha;
    const Eigen::Vector2d cam = li.position() - s.ell * Eigen::Vector2d(std::cos(zeta), std::sin(zeta));
    EXPECT_NEAR((cam - fk.ahead(d)).norm(), 0, 1e-9);
    auto m = fromMeasurement(s.ell, s.alpha, s.theta);
    EXPECT_NEAR(visform::core::angleDiff(m.beta, s.beta), 0, 1e-12);
  }
}

TEST(PolarState, TwoLeaderDeltaIsBearingDifference) {
  // Leaders at (1, 1) and (1, -1) seen from the origin: zeta = ±pi/4, delta = -pi/2.
  auto t = twoLeaderState(Pose2{1, 1, 0}, Pose2{1, -1, 0}, Pose2{0, 0, 0}, 0.0);
  EXPECT_NEAR(t.ik.ell, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(t.jk.ell, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(t.delta, -kPi / 2, 1e-12);
  EXPECT_NEAR(t.delta, visform::core::angleDiff(t.jk.zeta, t.ik.zeta), 1e-12);
}

// eq 5.6 against finite differences of the plant, d = 0 and 0.1.
TEST(FirstOrder, RatesMatchFiniteDifferences) {
  Rng rng(11);
  for (double d : {0.0, 0.1}) {
    for (int n = 0; n < 200; ++n) {
      const Driven fk = randomRobot(rng, 0, 0);
      const Driven li = randomLeaderNear(rng, fk);
      const auto x = leaderFollowerState(li.s.pose(), fk.s.pose(), d);
      const PolarRates r = polarRates(x, fk.u(), li.u(), d);
      const Eigen::Vector3d fd = fdRate(li, fk, d);
      EXPECT_NEAR(r.ell_dot, fd(0), 1e-5);
      EXPECT_NEAR(r.alpha_dot, fd(1), 1e-5);
      EXPECT_NEAR(r.theta_dot, fd(2), 1e-5);
    }
  }
}

// eq 5.7 / 5.13 / 5.16: the transformation inverts the (ell, alpha) rows, so that
// (ell, alpha)' = ubar + g_i u_i (eq 5.9) and theta' has the row of g-bar.
TEST(FirstOrder, LfTransformDecouples) {
  Rng rng(5);
  for (int n = 0; n < 100; ++n) {
    const double ell = rng.uniform(0.3, 4), beta = rng.uniform(-kPi, kPi);
    const double c = rng.uniform(0.05, 2) * (n % 2 ? 1 : -1);
    auto x = fromMeasurement(ell, rng.uniform(-kPi, kPi), 0.0);
    x.beta = beta;
    const Matrix32d g = followerMatrix(x, c);
    const Eigen::Matrix<double, 3, 2> gbar = g * lfInputTransform(ell, beta, c);
    EXPECT_NEAR((gbar.topRows<2>() - Eigen::Matrix2d::Identity()).norm(), 0, 1e-12);
    // eq 5.9 third row: theta' = sin b / d vbar + ell cos b / d wbar (+ omega_i)
    EXPECT_NEAR(gbar(2, 0), std::sin(beta) / c, 1e-12);
    EXPECT_NEAR(gbar(2, 1), ell * std::cos(beta) / c, 1e-12);
  }
}

// eq 5.20 / 5.24 / 5.27 against eq 5.19, and the third/fourth rows of g-bar (5.21).
TEST(FirstOrder, TlfTransformDecouples) {
  Rng rng(6);
  for (int n = 0; n < 100; ++n) {
    const double bi = rng.uniform(-kPi, kPi), bj = rng.uniform(-kPi, kPi);
    if (std::abs(std::sin(bj - bi)) < 0.1) continue;
    const double c = rng.uniform(0.05, 2);
    const double li = rng.uniform(0.3, 4), lj = rng.uniform(0.3, 4);
    Eigen::Matrix2d g;  // (ell_ik, ell_jk) rows of g in eq 5.19
    g << -std::cos(bi), -c * std::sin(bi), -std::cos(bj), -c * std::sin(bj);
    const Eigen::Matrix2d t = tlfInputTransform(bi, bj, c);
    EXPECT_NEAR((g * t - Eigen::Matrix2d::Identity()).norm(), 0, 1e-10);
    // alpha rows of g-bar (eq 5.21): −cos delta / (ell sin delta), 1 / (ell sin delta), ...
    const double sd = std::sin(bj - bi), cd = std::cos(bj - bi);
    Eigen::RowVector2d ai(std::sin(bi) / li, -c * std::cos(bi) / li);
    Eigen::RowVector2d aj(std::sin(bj) / lj, -c * std::cos(bj) / lj);
    EXPECT_NEAR((ai * t)(0), -cd / (li * sd), 1e-10);
    EXPECT_NEAR((ai * t)(1), 1 / (li * sd), 1e-10);
    EXPECT_NEAR((aj * t)(0), -1 / (lj * sd), 1e-10);
    EXPECT_NEAR((aj * t)(1), cd / (lj * sd), 1e-10);
    // theta rows: −(0, −1) t = (cos b_jk, −cos b_ik) / (c sin delta)
    EXPECT_NEAR(t(1, 0), std::cos(bj) / (c * sd), 1e-10);
    EXPECT_NEAR(t(1, 1), -std::cos(bi) / (c * sd), 1e-10);
  }
}

TEST(FirstOrder, LeaderVelocityIsRecoveredFromRates) {
  Rng rng(8);
  for (double d : {0.0, 0.1}) {
    for (int n = 0; n < 100; ++n) {
      const Driven fk = randomRobot(rng, 0, 0);
      const Driven li = randomLeaderNear(rng, fk);
      const auto x = leaderFollowerState(li.s.pose(), fk.s.pose(), d);
      const Eigen::Vector3d fd = fdRate(li, fk, d);
      const Eigen::Vector2d ui = leaderVelocity(x, {fd(0), fd(1), fd(2)}, fk.u(), d);
      EXPECT_NEAR(ui(0), li.s.v, 1e-4);
      EXPECT_NEAR(ui(1), li.s.w, 1e-5);
    }
  }
}
