// The safety filter on its own: a kinematic unicycle that tracks its
// commands exactly, a nominal law that drives straight, and robots seen
// through a camera with a limited field of view (NeighbourMemory).

#include <cmath>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "visform/control/safety_filter.hpp"
#include "visform/core/angles.hpp"
#include "visform/core/error.hpp"
#include "visform/model/polar_state.hpp"

using namespace visform;
using namespace visform::control;

namespace {

constexpr double kDt = 0.01;

struct Drive {
  SafetyConfig cfg;
  RobotLimits limits;
  core::Pose2 pose{0.0, 0.0, 0.0};
  double v = 1.0, w = 0.0;
  double half_fov = 0.52;  // 60 deg camera
  int active_ticks = 0;
  double min_axle = 1e9;
  double min_v = 1e9;

  // Drives the nominal (v_nom, 0) for `seconds` past `other` (standing),
  // seen while `visible(t)` and within the field of view.
  void run(const core::Pose2& other, double seconds, double v_nom,
           bool (*visible)(double) = nullptr) {
    SafetyFilter filter(cfg, limits);
    NeighbourMemory memory(cfg.memory);
    for (int n = 0; n * kDt < seconds; ++n) {
      const double t = n * kDt;
      const auto rel = model::leaderFollowerState(other, pose, limits.d);
      if (std::abs(rel.beta) < half_fov && (!visible || visible(t)))
        memory.see(t, pose, limits.d, 7, rel.ell, rel.alpha, rel.theta);
      Command nominal;
      nominal.v = v_nom;
      const SafetyOutcome out = filter.filter(nominal, pose, v, w, memory.at(t), kDt);
      active_ticks += out.active ? 1 : 0;
      v = out.command.v;
      w = out.command.w;
      min_v = std::min(min_v, v);
      pose.x += v * kDt * std::cos(pose.theta);
      pose.y += v * kDt * std::sin(pose.theta);
      pose.theta = core::wrapAngle(pose.theta + w * kDt);
      min_axle = std::min(min_axle, (pose.position() - other.position()).norm());
    }
  }
};

}  // namespace

TEST(SafetyFilter, StraightAtAStandingRobotStopsAtTheSafetyDistance) {
  Drive d;
  d.run({5.0, 0.0, 0.0}, 20.0, 1.0);
  const double stop = (d.pose.position() - Eigen::Vector2d(5.0, 0.0)).norm();
  EXPECT_GE(d.min_axle, d.cfg.distance);
  EXPECT_NEAR(stop, d.cfg.distance + kDistanceMargin, 1e-3);
  EXPECT_LT(std::abs(d.v), 1e-3);
  EXPECT_NEAR(d.pose.y, 0.0, 1e-9);  // braking only
  EXPECT_GT(d.active_ticks, 0);
}

TEST(SafetyFilter, AStandingRobotSlightlyOffTheLineIsNotHit) {
  Drive d;
  d.run({5.0, 0.15, 0.0}, 20.0, 1.0);  // still in view where it stops
  EXPECT_GE(d.min_axle, d.cfg.distance);
}

TEST(SafetyFilter, PassingBesideARobotIsNotSlowed) {
  Drive d;
  d.run({5.0, 1.0, 0.0}, 10.0, 1.0);
  EXPECT_EQ(d.active_ticks, 0);
  EXPECT_DOUBLE_EQ(d.min_v, 1.0);
  EXPECT_NEAR(d.min_axle, 1.0, 0.01);
  EXPECT_GT(d.pose.x, 9.0);
}

TEST(SafetyFilter, ARobotMovingAwayAheadIsFollowedClosely) {
  // The follower's own leader 1 m ahead, driving at the same speed: no
  // braking although a standing robot there would need it.
  SafetyConfig cfg;
  RobotLimits lim;
  SafetyFilter filter(cfg, lim);
  NeighbourMemory memory(cfg.memory);
  core::Pose2 own{0, 0, 0};
  for (int n = 0; n <= 30; ++n) {
    const double t = n * 0.03;
    const core::Pose2 own_t{t, 0, 0};
    const core::Pose2 ahead{1.0 + t, 0, 0};
    const auto rel = model::leaderFollowerState(ahead, own_t, 0.0);
    memory.see(t, own_t, 0.0, 1, rel.ell, rel.alpha, rel.theta);
    own = own_t;
  }
  Command nominal;
  nominal.v = 1.0;
  const auto out = filter.filter(nominal, own, 1.0, 0.0, memory.at(0.9), kDt);
  EXPECT_FALSE(out.active);
  EXPECT_EQ(out.closest, 1);
  EXPECT_NEAR(out.min_distance, 1.0, 1e-6);
}

namespace {
Neighbour neighbourAt(double x, double y) {
  Neighbour n;
  n.id = 1;
  n.position = {x, y};
  return n;
}
bool seenOnlyFirstSecond(double t) { return t < 1.0; }
}  // namespace

TEST(SafetyFilter, ARobotSeenThenLostIsAvoidedForMemorySeconds) {
  // The camera sees the standing robot 2.5 m ahead only during the first
  // second; memory 3 s keeps it long enough to stop clear of it.
  Drive d;
  d.cfg.memory = 3.0;
  d.run({2.5, 0.0, 0.0}, 3.5, 1.0, &seenOnlyFirstSecond);
  EXPECT_GE(d.min_axle, d.cfg.distance);
  EXPECT_GT(d.active_ticks, 0);
}

TEST(SafetyFilter, ARobotLostLongerThanMemoryIsForgotten) {
  SafetyConfig cfg;
  cfg.memory = 1.0;
  NeighbourMemory memory(cfg.memory);
  memory.see(0.0, {0, 0, 0}, 0.0, 4, 1.0, 0.0, 0.0);
  EXPECT_EQ(memory.at(0.5).size(), 1u);
  EXPECT_FALSE(memory.at(0.5).front().in_view);
  EXPECT_EQ(memory.at(1.0).size(), 1u);
  EXPECT_TRUE(memory.at(1.01).empty());
  // And without memory the same drive as above runs into it.
  Drive d;
  d.cfg.memory = 0.0;
  d.run({2.5, 0.0, 0.0}, 3.5, 1.0, &seenOnlyFirstSecond);
  EXPECT_LT(d.min_axle, d.cfg.distance);
}

TEST(SafetyFilter, AMovingRobotIsKeptAtItsPredictedPlace) {
  NeighbourMemory memory(1.0);
  // Seen straight ahead at 2 m, then 0.1 m closer every 0.1 s: coming at 1 m/s.
  for (int n = 0; n <= 10; ++n)
    memory.see(n * 0.1, {0, 0, 0}, 0.0, 5, 2.0 - 0.1 * n, core::kPi, core::kPi);  // beta = 0: ahead, facing us
  const auto later = memory.at(1.5);
  ASSERT_EQ(later.size(), 1u);
  EXPECT_NEAR(later.front().velocity.x(), -1.0, 0.05);
  EXPECT_NEAR(later.front().position.x(), 0.5, 0.05);
}

TEST(SafetyFilter, DisabledPassesTheLawThrough) {
  SafetyConfig cfg;
  cfg.enabled = false;
  SafetyFilter filter(cfg, RobotLimits{});
  Command nominal;
  nominal.v = 1.2;
  nominal.w = 0.4;
  const auto out = filter.filter(nominal, {0, 0, 0}, 1.0, 0.0, {neighbourAt(0.3, 0.0)},
                                 kDt);
  EXPECT_FALSE(out.active);
  EXPECT_DOUBLE_EQ(out.command.v, 1.2);
  EXPECT_DOUBLE_EQ(out.command.w, 0.4);
}

TEST(SafetyFilter, TooCloseAlreadyBacksAway) {
  SafetyFilter filter(SafetyConfig{}, RobotLimits{});
  Command nominal;
  nominal.v = 1.0;
  const auto out = filter.filter(nominal, {0, 0, 0}, 0.0, 0.0, {neighbourAt(0.5, 0.0)},
                                 kDt);
  EXPECT_TRUE(out.active);
  EXPECT_LT(out.command.v, 0.0);
}

TEST(SafetyFilter, BadConfigurationIsAnInputError) {
  SafetyConfig cfg;
  cfg.gamma = 0.0;
  EXPECT_THROW(SafetyFilter(cfg, RobotLimits{}), core::InputError);
}

namespace {
// The least distance between two box bodies: that of a corner of one to the other.
double boxDistance(const core::Pose2& a, const core::Pose2& b, const Eigen::Vector2d& half) {
  double out = 1e9;
  for (int k = 0; k < 2; ++k) {
    const core::Pose2& p = k ? b : a;
    const core::Pose2& q = k ? a : b;
    const Eigen::Vector2d u(std::cos(p.theta), std::sin(p.theta)), s(-u.y(), u.x());
    for (double sx : {-1.0, 1.0})
      for (double sy : {-1.0, 1.0})
        out = std::min(out, pointBoxDistance(p.position() + sx * half.x() * u + sy * half.y() * s,
                                             q.position(), q.theta, half));
  }
  return out;
}

// Turns in place at the law's 2 rad/s for 3 s next to a robot standing 0.55 m
// beside it (its bodies 0.09 m apart): the corners swing out to 0.34 m.
double turnBeside(bool enabled, int* active_ticks) {
  SafetyConfig cfg;
  cfg.enabled = enabled;
  const Eigen::Vector2d half(0.25, 0.23);
  SafetyFilter filter(cfg, RobotLimits{}, half);
  const core::Pose2 other{0.0, 0.55, 0.0};
  Neighbour n;
  n.id = 2;
  n.position = other.position();
  n.half_body = half;
  core::Pose2 pose{0.0, 0.0, 0.0};
  double w = 0.0, closest = 1e9;
  for (int k = 0; k < 300; ++k) {
    Command nominal;
    nominal.w = 2.0;
    const SafetyOutcome out = filter.filter(nominal, pose, 0.0, w, {n}, kDt);
    *active_ticks += out.active ? 1 : 0;
    w = out.command.w;
    pose.x += out.command.v * kDt * std::cos(pose.theta);
    pose.y += out.command.v * kDt * std::sin(pose.theta);
    pose.theta = core::wrapAngle(pose.theta + w * kDt);
    closest = std::min(closest, boxDistance(pose, other, half));
  }
  return closest;
}
}  // namespace

TEST(SafetyFilter, TurningBesideARobotDoesNotSwingACornerIntoIt) {
  // omega is filtered too: each corner c of the own box moves at
  // v e + omega J (c − a), so its distance to the other box is a barrier in (v, omega).
  int active = 0;
  EXPECT_GE(turnBeside(true, &active), kBodyGap - 1e-3);
  EXPECT_GT(active, 0);
  int off = 0;
  EXPECT_LT(turnBeside(false, &off), 0.0);  // without the filter the corner goes in
  EXPECT_EQ(off, 0);
}

TEST(SafetyFilter, TurningAwayFromARobotBesideIsNotChanged) {
  // The same robot beside, but far enough that the swing clears it (0.75 m).
  SafetyFilter filter(SafetyConfig{}, RobotLimits{});
  Neighbour n;
  n.position = {0.0, 0.75};
  Command nominal;
  nominal.v = 0.5;
  nominal.w = 2.0;
  const auto out = filter.filter(nominal, {0, 0, 0}, 0.5, 0.0, {n}, kDt);
  EXPECT_FALSE(out.active);
  EXPECT_DOUBLE_EQ(out.command.w, 2.0);
}

TEST(SafetyFilter, ACameraThatLooksAheadDoesNotReverseBlind) {
  Command nominal;
  nominal.v = -0.5;
  nominal.w = 0.3;
  // Rear::Unseen (the controller service): v >= 0 with nothing in view.
  SafetyFilter blind(SafetyConfig{}, RobotLimits{}, {0.25, 0.23}, Rear::Unseen);
  const auto out = blind.filter(nominal, {0, 0, 0}, -0.2, 0.0, {}, kDt);
  EXPECT_TRUE(out.active);
  EXPECT_DOUBLE_EQ(out.command.v, 0.0);
  EXPECT_DOUBLE_EQ(out.command.w, 0.3);
  // Ideal sensing sees the rear: the law's reversing passes.
  SafetyFilter seen(SafetyConfig{}, RobotLimits{});
  EXPECT_FALSE(seen.filter(nominal, {0, 0, 0}, -0.2, 0.0, {}, kDt).active);
  // A robot coming at a blind one from ahead (a leader without a camera):
  // that one is backed away from, as the barrier needs.
  Neighbour n = neighbourAt(0.6, 0.0);
  n.velocity = {-0.5, 0.0};
  Command forward;
  forward.v = 0.5;
  const auto away = blind.filter(forward, {0, 0, 0}, 0.5, 0.0, {n}, kDt);
  EXPECT_TRUE(away.active);
  EXPECT_NEAR(away.command.v, -0.5 + 2.0 * (0.6 - 0.55 - kDistanceMargin), 1e-6);
  // Standing still there, it only stops the law (no reversing).
  n.velocity = Eigen::Vector2d::Zero();
  n.position = {0.7, 0.0};
  Command back;
  back.v = -0.3;
  EXPECT_NEAR(blind.filter(back, {0, 0, 0}, 0.0, 0.0, {n}, kDt).command.v, 0.0, 1e-9);
}

TEST(SafetyFilter, WhatTheCameraDidNotShowIsDrivenIntoAtBlindSpeedOnly) {
  SafetyConfig cfg;  // blind_speed 0.3
  // Off by default: the law's command passes.
  Command fast_back;
  fast_back.v = -1.0;
  EXPECT_FALSE(SafetyFilter(cfg, RobotLimits{})
                   .filter(fast_back, {0, 0, 0}, -0.5, 0.0, {}, kDt, BlindSpots{true})
                   .active);
  cfg.blind = SafetyConfig::Blind::All;
  SafetyFilter filter(cfg, RobotLimits{});
  Command ahead;
  ahead.v = 1.2;
  ahead.w = 0.4;
  Command back;
  back.v = -1.0;
  const BlindSpots behind{false}, around{true};
  // A camera looking ahead: the law's forward command passes, its reversing
  // is blind (behind is never in the image).
  EXPECT_FALSE(filter.filter(ahead, {0, 0, 0}, 1.0, 0.0, {}, kDt, behind).active);
  auto out = filter.filter(back, {0, 0, 0}, -0.5, 0.0, {}, kDt, behind);
  EXPECT_TRUE(out.active);
  EXPECT_NEAR(out.command.v, -0.3, 1e-9);
  // Looking far off the heading: ahead is blind too; the turn stays the law's.
  out = filter.filter(ahead, {0, 0, 0}, 1.0, 0.0, {}, kDt, around);
  EXPECT_TRUE(out.active);
  EXPECT_NEAR(out.command.v, 0.3, 1e-9);
  EXPECT_NEAR(out.command.w, 0.4, 1e-9);
  // Without a camera (ideal sensing, exact observations): no such limit.
  EXPECT_FALSE(filter.filter(back, {0, 0, 0}, -0.5, 0.0, {}, kDt).active);
  EXPECT_FALSE(filter.filter(ahead, {0, 0, 0}, 1.0, 0.0, {}, kDt).active);
  // A robot coming at it from ahead at 1 m/s: backed away from faster than
  // blind speed, as fast as the barrier needs.
  Neighbour n = neighbourAt(0.6, 0.0);
  n.velocity = {-1.0, 0.0};
  out = filter.filter(ahead, {0, 0, 0}, 0.5, 0.0, {n}, kDt, behind);
  EXPECT_NEAR(out.command.v, -1.0 + 2.0 * (0.6 - 0.55 - kDistanceMargin), 1e-6);
  EXPECT_LT(out.command.v, -0.3);
  // Reverse: behind only.
  SafetyConfig rev = cfg;
  rev.blind = SafetyConfig::Blind::Reverse;
  EXPECT_FALSE(SafetyFilter(rev, RobotLimits{}).filter(ahead, {0, 0, 0}, 1.0, 0.0, {}, kDt, around).active);
  EXPECT_NEAR(SafetyFilter(rev, RobotLimits{}).filter(back, {0, 0, 0}, -0.5, 0.0, {}, kDt, around).command.v,
              -0.3, 1e-9);
  // blind_speed 0: no blind motion at all.
  cfg.blind_speed = 0.0;
  EXPECT_NEAR(
      SafetyFilter(cfg, RobotLimits{}).filter(ahead, {0, 0, 0}, 1.0, 0.0, {}, kDt, around).command.v,
      0.0, 1e-9);
}

TEST(SafetyFilter, TheQpIsTheLeastChangeWithinTheConstraints) {
  // v <= 0.5: only v changes.
  Eigen::Vector2d u = solveSafetyQp({1.0, 0.3}, 0.5, {{-1.0, 0.0, -0.5}});
  EXPECT_NEAR(u.x(), 0.5, 1e-12);
  EXPECT_NEAR(u.y(), 0.3, 1e-12);
  // One constraint in both, v + omega >= 1 from (0, 0) with rho = 1: the
  // projection in (v, rho omega), (0.5, 0.5).
  u = solveSafetyQp({0.0, 0.0}, 1.0, {{1.0, 1.0, 1.0}});
  EXPECT_NEAR(u.x(), 0.5, 1e-12);
  EXPECT_NEAR(u.y(), 0.5, 1e-12);
  // Two that bind at once: their vertex.
  u = solveSafetyQp({0.0, 0.0}, 1.0, {{1.0, 0.0, 0.2}, {0.0, 1.0, 0.4}});
  EXPECT_NEAR(u.x(), 0.2, 1e-12);
  EXPECT_NEAR(u.y(), 0.4, 1e-12);
  // Soft ones that exclude each other (v >= 1 and v <= 0): both missed by
  // 0.5; under a hard v <= 0.4 that one holds, and the larger miss is least.
  u = solveSafetyQp({0.3, 0.0}, 1.0, {{1.0, 0.0, 1.0}, {-1.0, 0.0, 0.0}});
  EXPECT_NEAR(u.x(), 0.5, 1e-12);
  u = solveSafetyQp({0.3, 0.0}, 1.0,
                    {{1.0, 0.0, 1.0}, {-1.0, 0.0, 0.0}, {-1.0, 0.0, -0.4, true}});
  EXPECT_NEAR(u.x(), 0.4, 1e-12);
}

TEST(SafetyFilter, AStandingRobotCloseByIsNotForgottenOutOfSight) {
  // Seen standing 0.6 m ahead (too close, later, for its markers to fit the
  // image): kept past `memory` while the own robot is still near it.
  NeighbourMemory memory(1.0);
  for (int n = 0; n <= 3; ++n) memory.see(n * 0.1, {0, 0, 0}, 0.0, 3, 0.6, core::kPi, core::kPi);
  ASSERT_EQ(memory.at(5.0, Eigen::Vector2d(0.0, 0.0)).size(), 1u);
  EXPECT_NEAR(memory.at(5.0, Eigen::Vector2d(0.0, 0.0)).front().position.x(), 0.6, 1e-6);
  EXPECT_TRUE(memory.at(5.0, Eigen::Vector2d(-3.0, 0.0)).empty());  // driven away: forgotten
  // A robot that was moving when lost is forgotten after `memory` s as before.
  NeighbourMemory moving(1.0);
  for (int n = 0; n <= 10; ++n) moving.see(n * 0.1, {0, 0, 0}, 0.0, 5, 0.9 - 0.05 * n, core::kPi, core::kPi);
  EXPECT_TRUE(moving.at(2.5, Eigen::Vector2d(0.0, 0.0)).empty());
}
