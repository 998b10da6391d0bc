// Closed-loop leader–follower tests with the §5.5 settings: leader from the
// origin on the line u = (1, 0) or the circle u = (1, 0.3), followers at
// (−2, −1, 0) / (−2, 1, 0) with specs (2.0, ±pi/4), all speeds starting at 0.01,
// k1 = k2 = beta1 = beta2 = 5, 10 ms control, vmax = 1.6.

#include <string>
#include <tuple>

#include <gtest/gtest.h>

#include "closed_loop.hpp"
#include "visform/core/angles.hpp"

using namespace visform::control;
using namespace visform::control::testing;
using visform::core::kPi;

namespace {

enum class Law { Psfb, RsfbTanh, OfbEps0001, OfbEps01 };

std::string lawName(Law l) {
  switch (l) {
    case Law::Psfb: return "Psfb";
    case Law::RsfbTanh: return "RsfbTanh";
    case Law::OfbEps0001: return "Ofb0001";
    case Law::OfbEps01: return "Ofb01";
  }
  return "?";
}

LoopSetup lfSetup(Law law, double d, bool circle, int follower) {
  LoopSetup s;
  s.self.d = d;
  s.leader_ref = circle ? Eigen::Vector2d(1.0, 0.3) : Eigen::Vector2d(1.0, 0.0);
  s.follower = {-2.0, follower == 0 ? -1.0 : 1.0, 0.0, 0.01, 0.0};
  s.spec.ell_d = 2.0;
  s.spec.second_d = follower == 0 ? kPi / 4 : -kPi / 4;  // alpha of eq 5.2 (psi = pi + alpha)
  switch (law) {
    case Law::Psfb: s.law.kind = LawKind::Psfb; break;
    case Law::RsfbTanh: s.law.kind = LawKind::Rsfb; break;
    case Law::OfbEps0001:
      s.law.kind = LawKind::Ofb;
      s.law.hgo_eps = 0.001;
      s.ideal_extras = false;
      break;
    case Law::OfbEps01:
      s.law.kind = LawKind::Ofb;
      s.law.hgo_eps = 0.1;
      s.ideal_extras = false;
      break;
  }
  return s;
}

void expectAccepted(const LoopTrace& tr, double settle_by, double vmax) {
  EXPECT_TRUE(tr.all_finite);
  EXPECT_LT(tr.settleTime(0.05), settle_by);
  const Eigen::Vector2d rms = tr.rms(tr.t.back() - 5.0);
  EXPECT_LT(rms(0), 0.02);
  EXPECT_LT(rms(1), 0.02);
  EXPECT_LE(tr.max_abs_v, vmax + 1e-12);
  EXPECT_EQ(tr.cmd.back().status, CommandStatus::Ok);
  // errors() reports the spec errors of the measured state.
  EXPECT_NEAR(tr.e.back()(0), tr.e_true.back()(0), 0.02);
  EXPECT_NEAR(tr.e.back()(1), tr.e_true.back()(1), 0.02);
}

// (law, d, circle, follower, robot wmax): 3 rad/s, or the thesis' 11.5 rad/s
// (the laws then bound themselves by LawConfig::omega_max).
using LfCase = std::tuple<Law, double, bool, int, double>;

class LeaderFollowerLoop : public ::testing::TestWithParam<LfCase> {};

}  // namespace

TEST_P(LeaderFollowerLoop, SettlesWithin8sAndTracks) {
  const auto [law, d, circle, follower, wmax] = GetParam();
  LoopSetup s = lfSetup(law, d, circle, follower);
  s.self.wmax = wmax;
  const LoopTrace tr = runLoop(s);
  expectAccepted(tr, 8.0, 1.6);
}

namespace {

std::string caseName(const ::testing::TestParamInfo<LfCase>& info) {
  const Law law = std::get<0>(info.param);
  const double d = std::get<1>(info.param);
  const bool circle = std::get<2>(info.param);
  const int follower = std::get<3>(info.param);
  const double wmax = std::get<4>(info.param);
  return lawName(law) + (d == 0.0 ? "_d0" : "_d01") + (circle ? "_circle" : "_line") + "_f" +
         std::to_string(follower) + (wmax > 3.0 ? "_wmax115" : "_wmax3");
}

}  // namespace

INSTANTIATE_TEST_SUITE_P(
    Section55, LeaderFollowerLoop,
    ::testing::Combine(::testing::Values(Law::Psfb, Law::RsfbTanh, Law::OfbEps0001, Law::OfbEps01),
                       ::testing::Values(0.0, 0.1), ::testing::Bool(), ::testing::Values(0, 1),
                       ::testing::Values(3.0, 11.5)),
    caseName);

// Vision-like sampling: a fresh measurement every 30 ms, held in between; OFB
// with eps = 0.01 (chosen for that period) predicts between samples.
TEST(LeaderFollowerLoopCamera, OfbWithHeldSamplesEvery30ms) {
  for (double d : {0.0, 0.1}) {
    for (bool circle : {false, true}) {
      for (int f : {0, 1}) {
        LoopSetup s = lfSetup(Law::OfbEps01, d, circle, f);
        s.law.hgo_eps = 0.01;
        s.camera_every = 3;
        SCOPED_TRACE("d=" + std::to_string(d) + " circle=" + std::to_string(circle) + " f=" + std::to_string(f));
        expectAccepted(runLoop(s), 8.0, 1.6);
      }
    }
  }
}

// §5.5, Figs 5.10–5.11: a smaller eps tracks better once the observer has
// converged and asks for more control effort while it converges. Here the
// leader already drives at 1 m/s (so the observers start with a rate error) and
// F, T are left unsaturated to expose the effort.
TEST(LeaderFollowerLoopEps, SmallerEpsTracksBetterAndPeaksHigher) {
  for (double d : {0.0, 0.1}) {
    for (bool circle : {false, true}) {
      auto run = [&](double eps) {
        LoopSetup s = lfSetup(Law::OfbEps01, d, circle, 0);
        s.law.hgo_eps = eps;
        s.leaders[0].v = 1.0;
        s.self.Fmax = 100;
        s.self.Tmax = 200;
        return runLoop(s);
      };
      const LoopTrace fast = run(0.001), slow = run(0.1);
      SCOPED_TRACE("d=" + std::to_string(d) + " circle=" + std::to_string(circle));
      EXPECT_LT(fast.rms(1.0).norm(), slow.rms(1.0).norm());
      EXPECT_GT(fast.peakEffort(0.0, 1.0)(0), 1.2 * slow.peakEffort(0.0, 1.0)(0));
      expectAccepted(fast, 8.0, 1.6);
      expectAccepted(slow, 8.0, 1.6);
    }
  }
}

// eq 5.41: pure sign chatters at 10 ms but stays bounded and near the spec.
TEST(LeaderFollowerLoopSign, SignSwitchStaysBoundedNearSpec) {
  for (double d : {0.0, 0.1}) {
    LoopSetup s = lfSetup(Law::RsfbTanh, d, true, 0);
    s.law.robust_switch = RobustSwitch::Sign;
    const LoopTrace tr = runLoop(s);
    EXPECT_TRUE(tr.all_finite);
    EXPECT_LE(tr.max_abs_v, 1.6);
    EXPECT_LT(tr.rms(10.0).norm(), 0.05);
  }
}

// Every command respects the limits and (v, w) equals own (v, w) + (F, T) dt.
TEST(LeaderFollowerLoopLimits, CommandsSaturatedAndConsistent) {
  for (double d : {0.0, 0.1}) {
    LoopSetup s = lfSetup(Law::OfbEps01, d, true, 1);
    s.self.wmax = 11.5;
    s.law.omega_max = 2.5;
    const LoopTrace tr = runLoop(s);
    visform::model::UnicycleState prev = s.follower;
    for (std::size_t i = 0; i < tr.cmd.size(); ++i) {
      const Command& c = tr.cmd[i];
      ASSERT_LE(std::abs(c.v), s.self.vmax);
      ASSERT_LE(std::abs(c.w), 2.5);  // min(wmax, omega_max)
      ASSERT_LE(std::abs(c.F), s.self.Fmax);
      ASSERT_LE(std::abs(c.T), s.self.Tmax);
      ASSERT_NEAR(c.v, prev.v + c.F * s.dt, 1e-9);
      ASSERT_NEAR(c.w, prev.w + c.T * s.dt, 1e-9);
      // The plant integrates F, T exactly: its velocities after the period are the command.
      ASSERT_NEAR(tr.follower[i].v, c.v, 1e-9);
      ASSERT_NEAR(tr.follower[i].w, c.w, 1e-9);
      if (d == 0.0) {
        ASSERT_GE(tr.follower[i].v, s.law.vmin - 1e-9);  // Remark 5.1.4
      }
      prev = tr.follower[i];
    }
  }
}

// Without eq 5.44's model term the HGO is a plain differentiator: eps = 0.1
// then lags so much that the formation never settles, while eps = 0.001 still
// does; the model term (the default) makes both settle.
TEST(LeaderFollowerLoopEps, ModelFreeObserverNeedsSmallEps) {
  for (double d : {0.0, 0.1}) {
    auto run = [&](double eps, bool model) {
      LoopSetup s = lfSetup(Law::OfbEps01, d, false, 0);
      s.law.hgo_eps = eps;
      s.law.hgo_model = model;
      return runLoop(s);
    };
    SCOPED_TRACE("d=" + std::to_string(d));
    expectAccepted(run(0.001, false), 8.0, 1.6);
    const LoopTrace slow = run(0.1, false);
    EXPECT_GT(slow.rms(10.0).maxCoeff(), 0.03);
    expectAccepted(run(0.1, true), 8.0, 1.6);
  }
}
