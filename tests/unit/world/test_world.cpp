#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "visform/core/angles.hpp"
#include "visform/world/oracle.hpp"
#include "visform/world/run_record.hpp"
#include "visform/world/world.hpp"

using namespace visform;
using namespace visform::world;

namespace {

WorldSetup threeRobots() {
  WorldSetup s;
  s.robots = {{1, {0, 0, 0}, 0.5, {}, 0.0},
              {2, {-1, 0.5, 0}, 0.0, {}, 0.1},
              {3, {-1, -0.5, 0}, 0.0, {}, 0.1}};
  s.odom_noise = {0.01, 0.02};
  s.seed = 7;
  return s;
}

}  // namespace

TEST(Oracle, MatchesThePolarDefinitions) {
  // Leader 1 m ahead on the same heading, d = 0: ell = 1, alpha = 0, theta = 0.
  auto o = oracleObservation(4, {1, 0, 0}, {0, 0, 0}, 0.0, 0.0);
  EXPECT_EQ(o.robot_id, 4);
  EXPECT_NEAR(o.ell, 1.0, 1e-12);
  EXPECT_NEAR(o.alpha, 0.0, 1e-12);
  EXPECT_NEAR(o.zc, 1.0, 1e-12);
  // Follower at (0,0,0) with d = 0.2, leader at (1, 1) heading π/2.
  o = oracleObservation(1, {1, 1, core::kPi / 2}, {0, 0, 0}, 0.2, 0.3);
  const double zeta = std::atan2(1.0, 0.8);
  EXPECT_NEAR(o.ell, std::hypot(0.8, 1.0), 1e-12);                     // eq 5.1
  EXPECT_NEAR(o.alpha, core::wrapAngle(zeta - core::kPi / 2), 1e-12);  // eq 5.2
  EXPECT_NEAR(o.theta, core::kPi / 2, 1e-12);                          // eq 5.3
  // eq 4.2–4.4 are consistent with the pan angle: theta_t − theta_m = alpha,
  // theta_p + theta_m = theta, theta_t = zeta − (theta_k + theta_p).
  EXPECT_NEAR(o.theta_t - o.theta_m, o.alpha, 1e-12);
  EXPECT_NEAR(0.3 + o.theta_m, o.theta, 1e-12);
  EXPECT_NEAR(o.theta_t, zeta - 0.3, 1e-12);
}

TEST(PanJoint, RateLimited) {
  PanJoint p;
  p.rate = 2.0;
  p.setCommand(1.0);
  for (int i = 0; i < 10; ++i) p.step(0.01);
  EXPECT_NEAR(p.angle, 0.2, 1e-12);
  for (int i = 0; i < 100; ++i) p.step(0.01);
  EXPECT_DOUBLE_EQ(p.angle, 1.0);
  p.setCommand(std::nan(""));
  EXPECT_DOUBLE_EQ(p.command, 1.0);
}

TEST(World, TicksAdvanceTenPhysicsSteps) {
  World w(threeRobots());
  for (int i = 0; i < 100; ++i) w.advance();
  EXPECT_EQ(w.tick(), 100);
  EXPECT_NEAR(w.time(), 1.0, 1e-12);
  // Robot 1 started at 0.5 m/s and was never commanded otherwise.
  EXPECT_NEAR(w.truth(1).pose.x, 0.5, 1e-3);
  EXPECT_NEAR(w.truth(1).v, 0.5, 1e-9);
  EXPECT_NEAR(w.truth(2).pose.x, -1.0, 1e-9);
}

TEST(World, DeadRobotBrakesAndIgnoresCommands) {
  World w(threeRobots());
  w.setCommand(2, 1.0, 0.0);
  for (int i = 0; i < 100; ++i) w.advance();
  EXPECT_GT(w.truth(2).v, 0.9);
  w.kill(2, "no cmd_vel for 2 s");
  w.setCommand(2, 1.0, 0.0);
  for (int i = 0; i < 100; ++i) w.advance();
  EXPECT_NEAR(w.truth(2).v, 0.0, 1e-6);
  EXPECT_FALSE(w.truth(2).alive);
  auto ev = w.takeEvents();
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, "dead");
  EXPECT_EQ(ev[0].robots, std::vector<int>{2});
  EXPECT_NEAR(ev[0].t, 1.0, 1e-12);
  w.revive(2, "cmd_vel again");
  w.setCommand(2, 0.5, 0.0);
  for (int i = 0; i < 100; ++i) w.advance();
  EXPECT_TRUE(w.truth(2).alive);
  EXPECT_NEAR(w.truth(2).v, 0.5, 1e-6);
  ev = w.takeEvents();
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, "revived");
}

TEST(World, CollisionEventsStartAndEnd) {
  WorldSetup s;
  s.robots = {{1, {0, 0, 0}, 0.0, {}, 0.0}, {2, {1, 0, core::kPi}, 0.0, {}, 0.0}};
  World w(s);
  w.setCommand(1, 0.5, 0);
  w.setCommand(2, 0.5, 0);
  for (int i = 0; i < 100; ++i) w.advance();
  w.setCommand(1, -0.5, 0);
  w.setCommand(2, -0.5, 0);
  for (int i = 0; i < 100; ++i) w.advance();
  auto ev = w.takeEvents();
  ASSERT_GE(ev.size(), 2u);
  EXPECT_EQ(ev.front().kind, "collision");
  EXPECT_EQ(ev.front().robots, (std::vector<int>{1, 2}));
  EXPECT_EQ(ev.back().kind, "collision_end");
}

// What is on disk before a flush is whole rows only: a world killed between
// flushes (the launcher's SIGKILL, an abort) leaves a parseable file.
TEST(World, GroundTruthFileHoldsWholeRowsBetweenFlushes) {
  World w(threeRobots());
  const auto path = (std::filesystem::temp_directory_path() / "visform_world_gt_rows.csv").string();
  GroundTruthCsv csv(path, w.ids());
  std::size_t rows_on_disk = 0;
  for (int i = 0; i < 2000; ++i) {
    w.advance();
    csv.write(w.time(), w.truth());
    if (i % 97 != 0) continue;
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    ASSERT_FALSE(text.empty());
    ASSERT_EQ(text.back(), '\n') << "a row cut at byte " << text.size() << " after row " << i;
    rows_on_disk = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) - 1;
  }
  EXPECT_GT(rows_on_disk, 1000u);  // rows reach the disk on their own, not only at flush()
}

TEST(World, SameSetupGivesIdenticalGroundTruthFiles) {
  auto run = [](const std::string& path) {
    World w(threeRobots());
    GroundTruthCsv csv(path, w.ids());
    for (int i = 0; i < 300; ++i) {
      for (int id : w.ids()) {
        const auto o = w.odometry(id);  // noisy, seeded
        w.setCommand(id, 0.4 + 0.1 * o.v, 0.5 * std::sin(0.01 * i) + o.w);
      }
      w.setPanCommand(2, 0.5);
      w.advance();
      csv.write(w.time(), w.truth());
    }
    csv.flush();
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  const auto dir = std::filesystem::temp_directory_path();
  const auto a = run((dir / "visform_world_gt_a.csv").string());
  const auto b = run((dir / "visform_world_gt_b.csv").string());
  EXPECT_GT(a.size(), 10000u);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a.substr(0, a.find('\n')),
            "t,x_1,y_1,theta_1,v_1,w_1,alive_1,x_2,y_2,theta_2,v_2,w_2,alive_2,x_3,y_3,theta_3,v_3,"
            "w_3,alive_3");
}

TEST(World, OdometryNoiseHasTheConfiguredSpread) {
  World w(threeRobots());
  double sum = 0, sum2 = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const double e = w.odometry(2).w - w.truth(2).w;
    sum += e;
    sum2 += e * e;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.002);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.02, 0.002);
}
