// The feasibility check (scenario/feasibility.hpp): per trajectory type, a
// spec the robots can hold and one they cannot, with the demanded number.

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "visform/scenario/feasibility.hpp"

using namespace visform;

namespace {

scenario::Scenario parse(const std::string& robots, double duration = 20) {
  const std::string text = "time: {dt: 0.01, duration: " + std::to_string(duration) +
                           "}\ndefaults: {d: 0.1, vmax: 1.6, wmax: 11.5}\nrobots:\n" + robots;
  return scenario::parseScenario(text, "f.yaml");
}

std::vector<std::string> messages(const scenario::Feasibility& f) {
  std::vector<std::string> out;
  for (const auto& v : f.violations) out.push_back(scenario::message(v));
  return out;
}

const scenario::RobotDemand& demandOf(const scenario::Feasibility& f, int id) {
  for (const auto& d : f.robots)
    if (d.robot == id) return d;
  throw std::runtime_error("no robot");
}

// ell 2 behind a circling leader at 45 deg, by hand: the rigid formation turns
// about C; the camera c sits at P_1 − ell (cos(th + a), sin(th + a)) and the
// axle on the circle of radius sqrt(|c − C|^2 − d^2) about C.
double circleSpeed(double v, double w, double ell, double alpha, double d) {
  const Eigen::Vector2d centre(0.0, v / w);  // leader at the origin, heading 0
  const Eigen::Vector2d c = -ell * Eigen::Vector2d(std::cos(alpha), std::sin(alpha));
  return w * std::sqrt((c - centre).squaredNorm() - d * d);
}

}  // namespace

TEST(Feasibility, Line) {
  const std::string leader = "  - {id: 1, pose: [0, 0, 0], speed: 1.0, trajectory: {type: line, v: 1.0}}\n";
  auto f = scenario::checkFeasibility(
      parse(leader + "  - {id: 2, pose: [-1.1, 0, 0], speed: 1.0, follow: {leader: 1, ell: 1.0, alpha: 0}}\n"));
  EXPECT_TRUE(f.ok()) << ::testing::PrintToString(messages(f));
  EXPECT_NEAR(demandOf(f, 2).max_v, 1.0, 1e-6);
  EXPECT_NEAR(demandOf(f, 2).max_w, 0.0, 1e-9);
  f = scenario::checkFeasibility(parse(
      leader + "  - {id: 2, pose: [-1.1, 0, 0], vmax: 0.8, speed: 0.8, follow: {leader: 1, ell: 1.0, alpha: 0}}\n"));
  ASSERT_EQ(messages(f), std::vector<std::string>{"robot 2 needs 1.00 m/s on the line; vmax 0.8"});
  EXPECT_EQ(f.violations[0].kind, scenario::DemandKind::Speed);
}

TEST(Feasibility, Circle) {
  const std::string leader =
      "  - {id: 1, pose: [0, 0, 0], speed: 1.0, trajectory: {type: circle, v: 1.0, w: 0.5}}\n";
  const std::string outer = "  - {id: 2, pose: [-1.5, -1.4, 0], speed: 1.0, follow: {leader: 1, ell: 2.0, alpha_deg: 45}}\n";
  const std::string inner = "  - {id: 3, pose: [-1.5, 1.4, 0], speed: 1.0, follow: {leader: 1, ell: 2.0, alpha_deg: -45}}\n";
  auto f = scenario::checkFeasibility(parse(leader + outer + inner));
  ASSERT_EQ(f.violations.size(), 1u) << ::testing::PrintToString(messages(f));
  const double need = circleSpeed(1.0, 0.5, 2.0, M_PI / 4, 0.1);
  EXPECT_NEAR(f.violations[0].need, need, 1e-3);  // once the leader has its turn rate
  EXPECT_EQ(scenario::message(f.violations[0]), "robot 2 needs 1.85 m/s on its circle of radius 3.69 m; vmax 1.6");
  // The inner robot never needs more than at the start, before the leader turns.
  EXPECT_LT(circleSpeed(1.0, 0.5, 2.0, -M_PI / 4, 0.1), 1.0);
  EXPECT_NEAR(demandOf(f, 3).max_v, 1.0, 1e-6);
  EXPECT_NEAR(demandOf(f, 2).max_w, 0.5, 1e-6);
  // The same formation on a wider circle holds.
  f = scenario::checkFeasibility(parse(
      "  - {id: 1, pose: [0, 0, 0], speed: 1.0, trajectory: {type: circle, v: 1.0, w: 0.3}}\n" + outer + inner));
  EXPECT_TRUE(f.ok()) << ::testing::PrintToString(messages(f));
  EXPECT_NEAR(demandOf(f, 2).max_v, circleSpeed(1.0, 0.3, 2.0, M_PI / 4, 0.1), 1e-3);
}

TEST(Feasibility, CircleThroughTheChain) {
  // Each link on the outside adds its offset: the second robot of the chain
  // needs more than the first, and only it is beyond vmax.
  const std::string text =
      "  - {id: 1, pose: [0, 0, 0], speed: 0.8, trajectory: {type: circle, v: 0.8, w: 0.3}}\n"
      "  - {id: 2, pose: [-1.5, -1.4, 0], speed: 0.8, follow: {leader: 1, ell: 2.0, alpha_deg: 45}}\n"
      "  - {id: 3, pose: [-3, -2.8, 0], speed: 0.8, follow: {leader: 2, ell: 2.0, alpha_deg: 45}}\n";
  const auto f = scenario::checkFeasibility(parse(text));
  EXPECT_LT(demandOf(f, 2).max_v, 1.6);
  EXPECT_GT(demandOf(f, 3).max_v, demandOf(f, 2).max_v);
  ASSERT_EQ(f.violations.size(), 1u) << ::testing::PrintToString(messages(f));
  EXPECT_EQ(f.violations[0].robot, 3);
}

TEST(Feasibility, WaypointCorners) {
  const std::string followers =
      "  - {id: 2, pose: [-1.1, 0, 0], speed: 0.8, follow: {leader: 1, ell: 1.0, alpha: 0}}\n"
      "  - {id: 3, pose: [-2.2, 0, 0], speed: 0.8, follow: {leader: 2, ell: 1.0, alpha: 0}}\n";
  // A right-angle corner taken hard (heading gain 2): the column swings round it.
  auto f = scenario::checkFeasibility(parse(
      "  - {id: 1, pose: [0, 0, 0], speed: 0.8, trajectory: {type: waypoints, v: 0.8, "
      "points: [[8, 0], [8, 8], [0, 8]]}}\n" + followers, 30));
  ASSERT_EQ(f.violations.size(), 2u) << ::testing::PrintToString(messages(f));
  EXPECT_EQ(f.violations[0].robot, 2);
  EXPECT_EQ(f.violations[1].robot, 3);
  EXPECT_GT(f.violations[1].need, f.violations[0].need);
  EXPECT_NE(scenario::message(f.violations[0]).find("at the corner near (8, 0); vmax 1.6"), std::string::npos)
      << scenario::message(f.violations[0]);
  // Gentle corners (20 deg each, heading gain 0.5) hold.
  f = scenario::checkFeasibility(parse(
      "  - {id: 1, pose: [0, 0, 0], speed: 0.8, trajectory: {type: waypoints, v: 0.8, heading_gain: 0.5, "
      "points: [[6, 0], [12, 2.2], [18, 2.2]]}}\n" + followers, 30));
  EXPECT_TRUE(f.ok()) << ::testing::PrintToString(messages(f));
  EXPECT_GT(demandOf(f, 3).max_w, 0.05);  // it did turn
}

TEST(Feasibility, ProfileSpeedAndTurnBound) {
  const std::string follower =
      "  - {id: 2, pose: [-1.1, -1.0, 0], speed: 1.0, follow: {leader: 1, ell: 1.4, alpha_deg: 45}}\n";
  auto profile = [&](const std::string& points) {
    return parse("  - {id: 1, pose: [0, 0, 0], speed: 1.0, trajectory: {type: profile, points: " + points +
                 "}}\n" + follower);
  };
  auto f = scenario::checkFeasibility(profile("[[0, 1.0, 0], [5, 1.0, 0.2], [10, 1.0, 0.2]]"));
  EXPECT_TRUE(f.ok()) << ::testing::PrintToString(messages(f));
  // Turning harder than the law's bound (omega_max 3 < wmax 11.5), and faster on the outside.
  f = scenario::checkFeasibility(profile("[[0, 1.0, 0], [5, 1.0, 0], [6, 0.6, 3.5], [8, 0.6, 3.5]]"));
  ASSERT_EQ(f.violations.size(), 2u) << ::testing::PrintToString(messages(f));
  EXPECT_EQ(f.violations[0].kind, scenario::DemandKind::Speed);
  EXPECT_EQ(f.violations[1].kind, scenario::DemandKind::TurnRate);
  EXPECT_NEAR(f.violations[1].need, 3.5, 1e-3);
  const std::string m = scenario::message(f.violations[1]);
  EXPECT_EQ(m.substr(0, 28), "robot 2 needs 3.50 rad/s at ") << m;
  EXPECT_NE(m.find("; turn bound (law.omega_max) 3"), std::string::npos) << m;
}

TEST(Feasibility, TwoLeaderFollowerIsPlacedOnItsSide) {
  const auto f = scenario::checkFeasibility(parse(
      "  - {id: 1, pose: [0, 0, 0], speed: 0.8, trajectory: {type: circle, v: 0.8, w: 0.2}}\n"
      "  - {id: 2, pose: [-1.1, -1.0, 0], speed: 0.8, follow: {leader: 1, ell: 1.4, alpha_deg: 45}}\n"
      "  - {id: 3, pose: [-2.4, -0.4, 0], speed: 0.8, follow: {leaders: [1, 2], ell: [2.4, 1.3]}}\n"));
  EXPECT_TRUE(f.ok()) << ::testing::PrintToString(messages(f));
  // Robot 2's camera sits at (-0.99, -0.99), its axle at (-1.09, -0.99); the
  // circles about robots 1 and 2 meet at (-2.33, -0.60), the designed place
  // behind both, and at (-0.82, -2.26). About the centre (0, 4) of the turn
  // the first needs 0.2 * 5.16 = 1.03 m/s, the mirror place 0.2 * 6.32 = 1.26.
  EXPECT_NEAR(demandOf(f, 3).max_v, 0.2 * std::sqrt(2.325 * 2.325 + 4.597 * 4.597 - 0.01), 0.01);
}
