// Two-leader–follower (s = (ell_ik, ell_jk)) closed loops, and the 7-robot
// formation of §5.5 (Fig. 5.23) with chained leader–follower and two-leader
// followers.

#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "closed_loop.hpp"
#include "visform/core/angles.hpp"
#include "visform/model/first_order.hpp"
#include "visform/model/polar_state.hpp"
#include "visform/model/unicycle.hpp"

using namespace visform;
using namespace visform::control;
using namespace visform::control::testing;
using core::kPi;

namespace {

LoopSetup tlfSetup(LawKind kind, double d, bool circle) {
  LoopSetup s;
  s.self.d = d;
  s.law.kind = kind;
  s.leader_ref = circle ? Eigen::Vector2d(1.0, 0.3) : Eigen::Vector2d(1.0, 0.0);
  s.spec.mode_leaders = 2;
  s.leaders[0] = {0, 0, 0, 0.01, 0};
  s.leaders[1] = {0, -2, 0, 0.01, 0};
  s.follower = {-3, -1.5, 0, 0.01, 0};
  s.spec.ell_d = std::hypot(1.5, 1.0);
  s.spec.second_d = std::hypot(1.5, 1.0);
  if (kind == LawKind::Ofb) s.ideal_extras = false;
  return s;
}

}  // namespace

TEST(TwoLeaderLoop, EveryLawSettlesOnLineAndCircle) {
  for (LawKind kind : {LawKind::Psfb, LawKind::Rsfb, LawKind::Ofb}) {
    for (double d : {0.0, 0.1}) {
      for (bool circle : {false, true}) {
        for (double eps : {0.001, 0.1}) {
          if (kind != LawKind::Ofb && eps == 0.1) continue;
          LoopSetup s = tlfSetup(kind, d, circle);
          s.law.hgo_eps = eps;
          SCOPED_TRACE("law=" + std::to_string(static_cast<int>(kind)) + " d=" + std::to_string(d) +
                       " circle=" + std::to_string(circle) + " eps=" + std::to_string(eps));
          const LoopTrace tr = runLoop(s);
          EXPECT_TRUE(tr.all_finite);
          EXPECT_LT(tr.settleTime(0.05), 8.0);
          EXPECT_LT(tr.rms(10.0).maxCoeff(), 0.02);
          EXPECT_LE(tr.max_abs_v, 1.6);
          EXPECT_EQ(tr.cmd.back().status, CommandStatus::Ok);
        }
      }
    }
  }
}

namespace {

// The 7-robot formation: robot 1 leads on the circle; edges of Fig. 5.23.
struct Edge {
  int robot;
  int leader_i;
  int leader_j;  // −1 for leader–follower
  double s1, s2;
};

const std::vector<Edge> kSevenRobots = {
    {2, 1, -1, 1.2, kPi / 6},   {3, 1, -1, 1.5, -kPi / 3}, {4, 2, -1, 1.2, 0.0},
    {7, 3, -1, 1.5, -kPi / 3},  {5, 1, 2, 2.7514, 2.0938}, {6, 1, 3, 1.6125, 1.3306}};

struct FormationRun {
  double worst_settle = 0.0;
  double worst_rms = 0.0;
  double max_abs_v = 0.0;
  bool finite = true;
};

FormationRun runSevenRobots(double d, double wmax, const LawConfig& law, double duration) {
  // Initial poses of §5.5 (q_l, q_1..q_6 → robots 1..7), speeds 0.01.
  std::array<model::UnicycleState, 8> q{};
  const double init[7][2] = {{0, -5}, {-3, -8}, {-3, -2}, {-3, -10}, {-3, -6}, {-3, -4}, {-3, 0}};
  for (int r = 1; r <= 7; ++r) q[r] = {init[r - 1][0], init[r - 1][1], 0.0, 0.01, 0.0};
  RobotLimits self;
  self.d = d;
  self.wmax = wmax;
  std::vector<std::unique_ptr<FollowerController>> ctrl;
  for (const Edge& e : kSevenRobots) {
    FollowerSpec spec;
    spec.mode_leaders = e.leader_j < 0 ? 1 : 2;
    spec.ell_d = e.s1;
    spec.second_d = e.s2;
    ctrl.push_back(makeFollowerController(law, self, spec));
  }
  const double dt = 0.01;
  const int steps = static_cast<int>(std::lround(duration / dt));
  std::vector<std::vector<Eigen::Vector2d>> err(kSevenRobots.size());
  FormationRun out;
  const model::SpeedLimits lim{self.vmax, self.wmax};
  for (int k = 0; k < steps; ++k) {
    std::array<Eigen::Vector2d, 8> acc{};
    acc[1] = {std::clamp(10.0 * (1.0 - q[1].v), -10.0, 10.0), std::clamp(10.0 * (0.3 - q[1].w), -20.0, 20.0)};
    for (std::size_t n = 0; n < kSevenRobots.size(); ++n) {
      const Edge& e = kSevenRobots[n];
      FollowerSample smp;
      smp.v = q[e.robot].v;
      smp.w = q[e.robot].w;
      const int ls[2] = {e.leader_i, e.leader_j};
      for (int i = 0; i < 2 && ls[i] >= 0; ++i) {
        const auto x = model::leaderFollowerState(q[ls[i]].pose(), q[e.robot].pose(), d);
        smp.leaders[i].valid = true;
        smp.leaders[i].ell = x.ell;
        smp.leaders[i].alpha = x.alpha;
        smp.leaders[i].theta = x.theta;
        if (law.kind == LawKind::Psfb) {  // exact extras (leaders are stepped first)
          const Eigen::Vector2d ui(q[ls[i]].v, q[ls[i]].w), uk(q[e.robot].v, q[e.robot].w);
          const auto r = model::polarRates(x, uk, ui, d);
          smp.leaders[i].rates = Eigen::Vector2d(r.ell_dot, r.alpha_dot);
          smp.leaders[i].leader_u = ui;
          smp.leaders[i].leader_du = acc[ls[i]];
        }
      }
      const Command c = ctrl[n]->step(smp, dt);
      out.finite = out.finite && std::isfinite(c.F) && std::isfinite(c.T);
      acc[e.robot] = {c.F, c.T};
    }
    for (int j = 0; j < 10; ++j)
      for (int r = 1; r <= 7; ++r) q[r] = model::rk4Step(q[r], acc[r](0), acc[r](1), dt / 10, lim);
    for (std::size_t n = 0; n < kSevenRobots.size(); ++n) {
      const Edge& e = kSevenRobots[n];
      const auto xi = model::leaderFollowerState(q[e.leader_i].pose(), q[e.robot].pose(), d);
      if (e.leader_j < 0) {
        err[n].push_back({e.s1 - xi.ell, core::angleDiff(e.s2, xi.alpha)});
      } else {
        const auto xj = model::leaderFollowerState(q[e.leader_j].pose(), q[e.robot].pose(), d);
        err[n].push_back({e.s1 - xi.ell, e.s2 - xj.ell});
      }
      out.max_abs_v = std::max(out.max_abs_v, std::abs(q[e.robot].v));
    }
  }
  for (const auto& en : err) {
    double settle = 0.0, ss = 0.0;
    int cnt = 0;
    for (int k = 0; k < steps; ++k) {
      if (en[k].cwiseAbs().maxCoeff() >= 0.05) settle = (k + 1) * dt;
      if ((k + 1) * dt > duration - 5.0) {
        ss += en[k].squaredNorm() / 2;
        ++cnt;
      }
    }
    out.worst_settle = std::max(out.worst_settle, settle);
    out.worst_rms = std::max(out.worst_rms, std::sqrt(ss / cnt));
  }
  return out;
}

}  // namespace

TEST(SevenRobotFormation, SettlesWithin20s) {
  // wmax 11.5 is the thesis' bound; the laws keep |omega| <= omega_max = 3.
  for (double wmax : {3.0, 11.5}) {
    for (double d : {0.0, 0.1}) {
      for (double eps : {0.001, 0.1, 0.0}) {  // 0: PSFB
        LawConfig law;
        law.kind = eps > 0 ? LawKind::Ofb : LawKind::Psfb;
        law.hgo_eps = eps > 0 ? eps : 0.01;
        const FormationRun r = runSevenRobots(d, wmax, law, 25.0);
        SCOPED_TRACE("wmax=" + std::to_string(wmax) + " d=" + std::to_string(d) +
                     " eps=" + std::to_string(eps));
        EXPECT_TRUE(r.finite);
        EXPECT_LT(r.worst_settle, 20.0);
        EXPECT_LT(r.worst_rms, 0.02);
        EXPECT_LE(r.max_abs_v, 1.6);
      }
    }
  }
}
