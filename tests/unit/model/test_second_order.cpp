// Every term of the second-order models (eq 5.11, 5.15, 5.22, 5.26) against
// finite differences of the plant along random trajectories with random
// velocities and accelerations, d = 0 and d = 0.1.

#include <cmath>

#include <gtest/gtest.h>

#include "plant_fixture.hpp"
#include "visform/model/first_order.hpp"
#include "visform/model/second_order.hpp"

using namespace visform::model;
using namespace visform::model::testing;
using visform::core::Rng;

namespace {

constexpr double kTol = 1e-6;
constexpr int kCases = 300;

PolarRates exactRates(const Driven& li, const Driven& fk, double d) {
  return polarRates(leaderFollowerState(li.s.pose(), fk.s.pose(), d), fk.u(), li.u(), d);
}

}  // namespace

TEST(SecondOrder, LeaderFollowerD0MatchesPlant) {  // eq 5.11
  Rng rng(21);
  for (int n = 0; n < kCases; ++n) {
    const Driven fk = randomRobot(rng, 0, 0);
    const Driven li = randomLeaderNear(rng, fk);
    const auto x = leaderFollowerState(li.s.pose(), fk.s.pose(), 0.0);
    const auto m = lfSecondOrderD0(x, exactRates(li, fk, 0.0), fk.s.v);
    const Eigen::Vector2d input(fk.F, fk.s.w);  // eq 5.12: (v_k', omega_k)
    const Eigen::Vector2d acc = m.accel(input, li.u(), li.du());
    const Eigen::Vector3d fd = fdAccel(li, fk, 0.0);
    EXPECT_NEAR(acc(0), fd(0), kTol) << "ell'' case " << n;
    EXPECT_NEAR(acc(1), fd(1), kTol) << "alpha'' case " << n;
    // theta' = omega_i − omega_k (last row of eq 5.11)
    EXPECT_NEAR(fdRate(li, fk, 0.0)(2), li.s.w - fk.s.w, 1e-6);
  }
}

TEST(SecondOrder, PrintedEq511AlphaRowIsWrong) {
  // The printed alpha row divides by ell instead of ell^2; with ell != 1 it
  // disagrees with the plant. This pins the correction.
  Rng rng(22);
  int wrong = 0;
  for (int n = 0; n < 50; ++n) {
    const Driven fk = randomRobot(rng, 0, 0);
    const Driven li = randomLeaderNear(rng, fk);
    const auto x = leaderFollowerState(li.s.pose(), fk.s.pose(), 0.0);
    const auto r = exactRates(li, fk, 0.0);
    auto m = lfSecondOrderD0(x, r, fk.s.v);
    m.g0(1) *= x.ell;      // printed: v_k (ell alpha' cos b − ell' sin b) / ell
    m.gv1(1, 0) *= x.ell;  // printed: −(ell alpha' cos a − ell' sin a) / ell
    const double acc = m.accel({fk.F, fk.s.w}, li.u(), li.du())(1);
    if (std::abs(acc - fdAccel(li, fk, 0.0)(1)) > 1e-3) ++wrong;
  }
  EXPECT_GT(wrong, 40);
}

TEST(SecondOrder, LeaderFollowerDMatchesPlant) {  // eq 5.15
  Rng rng(23);
  for (double d : {0.1, 0.0}) {
    for (int n = 0; n < kCases; ++n) {
      const Driven fk = randomRobot(rng, 0, 0);
      const Driven li = randomLeaderNear(rng, fk);
      const auto x = leaderFollowerState(li.s.pose(), fk.s.pose(), d);
      const auto m = lfSecondOrder(x, exactRates(li, fk, d), fk.u(), d);
      EXPECT_EQ(m.gv1.norm(), 0.0);  // u_i eliminated through the rates
      const Eigen::Vector2d acc = m.accel(fk.du(), Eigen::Vector2d(99, 99), li.du());
      const Eigen::Vector3d fd = fdAccel(li, fk, d);
      EXPECT_NEAR(acc(0), fd(0), kTol) << "ell'' d=" << d << " case " << n;
      EXPECT_NEAR(acc(1), fd(1), kTol) << "alpha'' d=" << d << " case " << n;
      EXPECT_NEAR(li.T - fk.T, fd(2), kTol);  // theta'' = omega_i' − omega_k'
    }
  }
}

// Transformed model (eq 5.14 / 5.17): with input = T(x) ubar the (ell, alpha)
// accelerations are ubar plus the drift and leader terms; the theta row of g-bar.
TEST(SecondOrder, TransformedLfModelIsDecoupled) {
  Rng rng(24);
  for (double d : {0.0, 0.1}) {
    for (int n = 0; n < 50; ++n) {
      Driven fk = randomRobot(rng, 0, 0);
      if (std::abs(fk.s.v) < 0.1) fk.s.v = 0.5;
      const Driven li = randomLeaderNear(rng, fk);
      const auto x = leaderFollowerState(li.s.pose(), fk.s.pose(), d);
      const Eigen::Vector2d ubar(rng.uniform(-2, 2), rng.uniform(-2, 2));
      const double c = d == 0.0 ? fk.s.v : d;
      const Eigen::Vector2d input = lfInputTransform(x.ell, x.beta, c) * ubar;
      const auto r = exactRates(li, fk, d);
      const auto m = d == 0.0 ? lfSecondOrderD0(x, r, fk.s.v) : lfSecondOrder(x, r, fk.u(), d);
      const Eigen::Vector2d acc = m.accel(input, li.u(), li.du());
      const Eigen::Vector2d rest = m.g0 + m.gv1 * li.u() + m.gv2 * li.du();
      EXPECT_NEAR((acc - rest - ubar).norm(), 0, 1e-10);
      // last row of g-bar (5.14: theta' ; 5.17: theta''): sin b / c, ell cos b / c
      const double last = -input(1);  // −omega_k (5.14) or −omega_k' (5.17)
      EXPECT_NEAR(last, std::sin(x.beta) / c * ubar(0) + x.ell * std::cos(x.beta) / c * ubar(1),
                  1e-10);
    }
  }
}

namespace {

void checkTlf(double d, Rng& rng) {
  for (int n = 0; n < kCases; ++n) {
    const Driven fk = randomRobot(rng, 0, 0);
    const Driven li = randomLeaderNear(rng, fk);
    const Driven lj = randomLeaderNear(rng, fk);
    const auto x = twoLeaderState(li.s.pose(), lj.s.pose(), fk.s.pose(), d);
    const auto ri = exactRates(li, fk, d), rj = exactRates(lj, fk, d);
    const auto m = d == 0.0 ? tlfSecondOrderD0(x, ri, rj, fk.s.v) : tlfSecondOrder(x, ri, rj, fk.u(), d);
    const Eigen::Vector2d input = d == 0.0 ? Eigen::Vector2d(fk.F, fk.s.w) : fk.du();
    Eigen::Vector4d U, dU;
    U << li.u(), lj.u();
    dU << li.du(), lj.du();
    const Eigen::Vector4d acc = m.accel(input, U, dU);
    const Eigen::Vector3d fi = fdAccel(li, fk, d), fj = fdAccel(lj, fk, d);
    EXPECT_NEAR(acc(0), fi(0), kTol) << "ell_ik'' d=" << d << " case " << n;
    EXPECT_NEAR(acc(1), fj(0), kTol) << "ell_jk'' d=" << d << " case " << n;
    EXPECT_NEAR(acc(2), fi(1), kTol) << "alpha_ik'' d=" << d << " case " << n;
    EXPECT_NEAR(acc(3), fj(1), kTol) << "alpha_jk'' d=" << d << " case " << n;
    // eq 5.24 / 5.27 decouple the s rows.
    if (std::abs(std::sin(x.delta)) > 0.1 && std::abs(fk.s.v) > 0.1) {
      const double c = d == 0.0 ? fk.s.v : d;
      const Eigen::Matrix2d t = tlfInputTransform(x.ik.beta, x.jk.beta, c);
      EXPECT_NEAR((m.gS() * t - Eigen::Matrix2d::Identity()).norm(), 0, 1e-9);
    }
  }
}

}  // namespace

TEST(SecondOrder, TwoLeaderD0MatchesPlant) {  // eq 5.22
  Rng rng(25);
  checkTlf(0.0, rng);
}

TEST(SecondOrder, TwoLeaderDMatchesPlant) {  // eq 5.26
  Rng rng(26);
  checkTlf(0.1, rng);
}
