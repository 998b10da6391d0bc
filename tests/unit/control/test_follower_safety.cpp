// Singularities and safe modes: leader lost, ell < ell_min, sin(delta) ~ 0,
// v below vmin (d = 0), non-finite input, bad configuration.

#include <array>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "closed_loop.hpp"
#include "visform/control/leader.hpp"
#include "visform/core/angles.hpp"
#include "visform/core/error.hpp"

using namespace visform;
using namespace visform::control;
using namespace visform::control::testing;
using core::kPi;

namespace {

LoopSetup baseSetup(double d) {
  LoopSetup s;
  s.self.d = d;
  s.law.kind = LawKind::Ofb;
  s.law.hgo_eps = 0.01;
  s.ideal_extras = false;
  s.spec.ell_d = 2.0;
  s.spec.second_d = kPi / 4;
  return s;
}

LeaderView seen(double ell, double alpha, double theta) {
  LeaderView v;
  v.valid = true;
  v.ell = ell;
  v.alpha = alpha;
  v.theta = theta;
  return v;
}

RobotLimits withD(double d) {
  RobotLimits r;
  r.d = d;
  return r;
}

FollowerSpec spec(int leaders, double s1, double s2) {
  FollowerSpec f;
  f.mode_leaders = leaders;
  f.ell_d = s1;
  f.second_d = s2;
  return f;
}

bool finiteCommand(const Command& c) {
  return std::isfinite(c.v) && std::isfinite(c.w) && std::isfinite(c.F) && std::isfinite(c.T);
}

}  // namespace

TEST(FollowerSafety, LeaderLostSlowsDownThenReacquires) {
  for (double d : {0.0, 0.1}) {
    LoopSetup s = baseSetup(d);
    s.lost_from = 6.0;
    s.lost_to = 7.0;
    s.duration = 16.0;
    const LoopTrace tr = runLoop(s);
    EXPECT_TRUE(tr.all_finite);
    double prev_v = 0.0;
    for (std::size_t i = 0; i < tr.t.size(); ++i) {
      const double t = tr.t[i] - s.dt;  // time of the sample
      if (t >= 6.0 && t < 7.0) {
        ASSERT_EQ(tr.cmd[i].status, CommandStatus::LeaderLost) << t;
        if (t > 6.0) {
          // decelerating at safe_decel, not turning
          ASSERT_NEAR(tr.follower[i].v, std::max(0.0, prev_v - s.law.safe_decel * s.dt), 1e-9);
          ASSERT_NEAR(tr.follower[i].w, 0.0, 1e-9);
        }
      }
      prev_v = tr.follower[i].v;
    }
    // It slowed down, fell behind, and recovered the formation after reacquiring.
    EXPECT_LT(tr.follower[699].v, tr.follower[599].v - 0.9);
    EXPECT_EQ(tr.cmd.back().status, CommandStatus::Ok);
    EXPECT_LT(tr.rms(12.0).maxCoeff(), 0.02);
  }
}

TEST(FollowerSafety, EllBelowMinimumStops) {
  for (double d : {0.0, 0.1}) {
    auto ctrl = makeFollowerController(baseSetup(d).law, withD(d), spec(1, 2.0, 0.0));
    FollowerSample smp;
    smp.v = 0.5;
    smp.w = 0.2;
    smp.leaders[0] = seen(0.2, 0.1, 0.0);
    const Command c = ctrl->step(smp, 0.01);
    EXPECT_EQ(c.status, CommandStatus::CollisionGuard);
    EXPECT_DOUBLE_EQ(c.F, -10.0);  // braking at Fmax
    EXPECT_NEAR(c.v, 0.4, 1e-12);
    EXPECT_NEAR(c.w, 0.0, 1e-12);
    EXPECT_NEAR(ctrl->errors()(0), 1.8, 1e-12);
  }
}

TEST(FollowerSafety, TwoLeaderSingularSinDelta) {
  // Both leaders straight ahead (one behind the other): delta = 0.
  for (double d : {0.0, 0.1}) {
    auto ctrl = makeFollowerController(LawConfig{}, withD(d), spec(2, 1.5, 2.5));
    FollowerSample smp;
    smp.v = 1.0;
    smp.leaders[0] = seen(1.0, 0.0, 0.0);
    smp.leaders[1] = seen(2.0, 0.0, 0.0);
    const Command c = ctrl->step(smp, 0.01);
    EXPECT_EQ(c.status, CommandStatus::TwoLeaderSingular);
    EXPECT_TRUE(finiteCommand(c));
    EXPECT_NEAR(c.v, 0.99, 1e-12);  // slowing at safe_decel = 1 m/s^2
    EXPECT_NEAR(ctrl->errors()(0), 0.5, 1e-12);
    EXPECT_NEAR(ctrl->errors()(1), 0.5, 1e-12);
  }
}

TEST(FollowerSafety, NonFiniteInputGivesSafeStop) {
  auto ctrl = makeFollowerController(LawConfig{}, RobotLimits{}, spec(1, 2.0, 0.0));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  FollowerSample smp;
  smp.v = 0.8;
  smp.leaders[0] = seen(nan, 0.0, 0.0);
  Command c = ctrl->step(smp, 0.01);
  EXPECT_EQ(c.status, CommandStatus::NonFiniteInput);
  EXPECT_TRUE(finiteCommand(c));
  EXPECT_NEAR(c.v, 0.7, 1e-12);  // braking at Fmax
  smp.leaders[0] = seen(2.0, 0.0, 0.0);
  smp.leaders[0].rates = Eigen::Vector2d(std::numeric_limits<double>::infinity(), 0.0);
  EXPECT_EQ(ctrl->step(smp, 0.01).status, CommandStatus::NonFiniteInput);
  smp.leaders[0].rates.reset();
  smp.v = nan;
  c = ctrl->step(smp, 0.01);
  EXPECT_TRUE(finiteCommand(c));
  EXPECT_EQ(c.v, 0.0);
  smp.v = 0.8;
  EXPECT_TRUE(finiteCommand(ctrl->step(smp, nan)));
  // Back to normal input: a normal command again.
  c = ctrl->step(smp, 0.01);
  EXPECT_TRUE(finiteCommand(c));
  EXPECT_TRUE(ctrl->errors().allFinite());
}

TEST(FollowerSafety, DZeroKeepsSpeedAboveVmin) {
  // Remark 5.1.4: robots start at 0.01 m/s, below vmin; the first command lifts v.
  auto ctrl = makeFollowerController(LawConfig{}, withD(0.0), spec(1, 2.0, kPi / 4));
  FollowerSample smp;
  smp.v = 0.01;
  smp.leaders[0] = seen(2.0, kPi / 4 + 0.3, -0.2);  // leader nearer than wanted: law brakes
  const Command c = ctrl->step(smp, 0.01);
  EXPECT_TRUE(finiteCommand(c));
  EXPECT_GE(c.v, LawConfig{}.vmin - 1e-12);
  EXPECT_EQ(c.status, CommandStatus::BelowVmin);
}

TEST(FollowerSafety, RejectsBadConfiguration) {
  EXPECT_THROW(makeFollowerController(LawConfig{}, RobotLimits{}, spec(3, 2.0, 0.0)),
               core::InputError);
  EXPECT_THROW(makeFollowerController(LawConfig{}, withD(-0.1), FollowerSpec{}), core::InputError);
  LawConfig bad;
  bad.hgo_eps = 0.0;
  EXPECT_THROW(makeFollowerController(bad, RobotLimits{}, FollowerSpec{}), core::InputError);
  bad = LawConfig{};
  bad.vmin = 0.0;
  EXPECT_THROW(makeFollowerController(bad, withD(0.0), FollowerSpec{}), core::InputError);
  EXPECT_NO_THROW(makeFollowerController(bad, withD(0.1), FollowerSpec{}));  // d > 0: vmin unused
  EXPECT_THROW(makeFollowerController(LawConfig{}, RobotLimits{}, spec(1, 0.1, 0.0)),
               core::InputError);  // ell_d below ell_min
  bad = LawConfig{};
  bad.hgo_alpha = {1.0};
  EXPECT_THROW(makeFollowerController(bad, RobotLimits{}, FollowerSpec{}), core::InputError);
  bad.hgo_alpha = {3.0, 3.0, 1.0};  // relative degree 3 works too
  EXPECT_NO_THROW(makeFollowerController(bad, RobotLimits{}, FollowerSpec{}));
}

// Logs and the ideal simulator's events keep the words the statuses had as strings.
TEST(CommandStatus, PrintsAsItsWords) {
  EXPECT_EQ(toString(CommandStatus::Ok), "ok");
  EXPECT_EQ(toString(CommandStatus::LeaderLost), "leader lost");
  EXPECT_EQ(toString(CommandStatus::CollisionGuard), "ell below ell_min (collision guard)");
  EXPECT_EQ(toString(CommandStatus::TwoLeaderSingular),
            "two-leader singular: sin(delta) ~ 0 (Remark 5.1.5)");
  EXPECT_EQ(toString(CommandStatus::BelowVmin), "v below vmin (Remark 5.1.4): accelerating");
  EXPECT_EQ(toString(CommandStatus::NonFiniteInput), "non-finite input");
  EXPECT_EQ(toString(CommandStatus::NonFiniteBraking), "non-finite input: braking");
  EXPECT_EQ(toString(CommandStatus::InternalNonFinite), "internal non-finite value: stopped");
  EXPECT_EQ(toString(CommandStatus::WaypointsDone), "waypoints done: stopping");
}

// resumeAt picks the leg nearest the pose, the first leg from the start pose too.
TEST(LeaderController, ResumesOnTheNearestLeg) {
  TrajectoryConfig cfg;
  cfg.kind = TrajectoryKind::Waypoints;
  cfg.v = 1.0;
  cfg.waypoints = {{4, 0}, {4, 4}, {0, 4}};
  const core::Pose2 start{0, 0, 0};
  struct Case {
    core::Pose2 pose;
    std::array<double, 2> next;  // the waypoint it must head for
  };
  for (const Case& k : {Case{{1, 0.1, 0}, {4, 0}}, Case{{4.1, 3, 0}, {4, 4}},
                        Case{{1, 4.1, 0}, {0, 4}}}) {
    LeaderController leader(cfg, {});
    leader.resumeAt(start, k.pose);
    const Reference r = leader.reference(0.0, k.pose);
    const double bearing = std::atan2(k.next[1] - k.pose.y, k.next[0] - k.pose.x);
    EXPECT_NEAR(r.w, cfg.heading_gain * core::angleDiff(bearing, k.pose.theta), 1e-12)
        << k.pose.x << ',' << k.pose.y;
  }
}
