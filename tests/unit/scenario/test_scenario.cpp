#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "visform/core/error.hpp"
#include "visform/scenario/scenario.hpp"

using namespace visform;

namespace {
const char* kGood = R"(name: two
seed: 7
time: {dt: 0.01, duration: 5, measurement_period: 0.03}
defaults:
  vmax: 1.6
  law: {type: ofb, k: [5, 5], omega_max: 2.5, hgo: {eps: 0.01, model: false}}
robots:
  - id: 1
    pose: [0, 0, 0]
    speed: 0.01
    trajectory: {type: circle, v: 1.0, w: 0.3}
  - id: 2
    pose: [-2, -1, 0]
    d: 0.1
    follow: {leader: 1, ell: 2.0, alpha_deg: 45}
    law: {type: rsfb, switch: sign}
  - id: 3
    pose: [-2, 1, 0]
    follow: {leaders: [1, 2], ell: [2.0, 1.5]}
)";

std::string errorOf(const std::string& text) {
  try {
    scenario::parseScenario(text, "s.yaml");
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return s.replace(p, from.size(), to);
}
}  // namespace

TEST(Scenario, ParsesRobotsLawsAndGraph) {
  auto sc = scenario::parseScenario(kGood, "s.yaml");
  EXPECT_EQ(sc.name, "two");
  EXPECT_EQ(sc.seed, 7u);
  EXPECT_DOUBLE_EQ(sc.time.measurement_period, 0.03);
  ASSERT_EQ(sc.robots.size(), 3u);
  const auto& r2 = sc.robot(2);
  EXPECT_DOUBLE_EQ(r2.limits.d, 0.1);
  EXPECT_EQ(r2.law.kind, control::LawKind::Rsfb);
  EXPECT_EQ(r2.law.robust_switch, control::RobustSwitch::Sign);
  EXPECT_DOUBLE_EQ(r2.law.hgo_eps, 0.01);  // inherited from defaults.law
  EXPECT_DOUBLE_EQ(r2.law.omega_max, 2.5);
  EXPECT_FALSE(r2.law.hgo_model);
  EXPECT_NEAR(r2.follow->second, M_PI / 4, 1e-12);
  EXPECT_EQ(sc.robot(3).law.kind, control::LawKind::Ofb);
  EXPECT_EQ(sc.graph.inDegree(3), 2);
  EXPECT_EQ(sc.followers(), (std::vector<int>{2, 3}));
  EXPECT_TRUE(sc.robot(1).isLeader());
  EXPECT_EQ(sc.robot(1).trajectory->kind, control::TrajectoryKind::Circle);
}

TEST(Scenario, ContinuousMeasurement) {
  auto sc = scenario::parseScenario(replace(kGood, "measurement_period: 0.03", "measurement_period: continuous"));
  EXPECT_TRUE(sc.time.continuous());
}

TEST(Scenario, CameraLatency) {
  EXPECT_DOUBLE_EQ(scenario::parseScenario(kGood).camera.latency, 0.0);  // default: none
  const std::string with = replace(kGood, "seed: 7", "seed: 7\ncamera: {period: 0.03, latency: 0.03}");
  EXPECT_DOUBLE_EQ(scenario::parseScenario(with).camera.latency, 0.03);
  EXPECT_NE(errorOf(replace(with, "latency: 0.03", "latency: 0.015")).find("camera.latency: must be a whole multiple of time.dt"),
            std::string::npos);
  EXPECT_NE(errorOf(replace(with, "latency: 0.03", "latency: 0.04")).find("camera.latency: must be at most camera.period"),
            std::string::npos);
  EXPECT_NE(errorOf(replace(with, "latency: 0.03", "latency: -0.01")).find("camera.latency"), std::string::npos);
}

TEST(Scenario, ErrorsNameFileLineFieldAndReason) {
  EXPECT_EQ(errorOf(replace(kGood, "seed: 7", "seed: 7\nbogus: 1")), "s.yaml:3: bogus: unknown key");
  EXPECT_EQ(errorOf(replace(kGood, "dt: 0.01", "dt: -0.01")),
            "s.yaml:3: time.dt: must be > 0, got -0.010000");
  EXPECT_EQ(errorOf(replace(kGood, "ell: 2.0, alpha_deg", "alpha_deg")),
            "s.yaml:15: robots[1].follow.ell: missing (required)");
  EXPECT_EQ(errorOf(replace(kGood, "k: [5, 5]", "k: [5, .nan]")),
            "s.yaml:6: defaults.law.k[1]: must be a finite number, got .nan");
  EXPECT_EQ(errorOf(replace(kGood, "type: rsfb", "type: pid")),
            "s.yaml:16: robots[1].law.type: 'pid' is not one of psfb, rsfb, ofb");
  EXPECT_EQ(errorOf(replace(kGood, "    pose: [-2, 1, 0]\n", "")),
            "s.yaml:17: robots[2].pose: missing (required)");
}

// YAML keys are unique within a mapping; yaml-cpp would keep the first and
// drop the second silently, at any depth.
TEST(Scenario, AKeyGivenTwiceInOneMappingIsAnError) {
  EXPECT_EQ(errorOf(replace(kGood, "seed: 7", "seed: 7\nseed: 8")),
            "s.yaml:3: seed: given twice in one mapping (first at line 2)");
  EXPECT_EQ(errorOf(replace(kGood, "dt: 0.01, duration: 5", "dt: 0.01, duration: 5, dt: 0.02")),
            "s.yaml:3: time.dt: given twice in one mapping (first at line 3)");
  EXPECT_EQ(errorOf(replace(kGood, "    d: 0.1\n", "    d: 0.1\n    d: 0.2\n")),
            "s.yaml:15: robots[1].d: given twice in one mapping (first at line 14)");
}

// A duration that no run can reach in ticks (1e308 once ran 0 steps and
// exited 0 with an empty summary), or shorter than one tick, is refused.
TEST(Scenario, ADurationOutsideOneTickToTheTickLimitIsAnError) {
  EXPECT_EQ(errorOf(replace(kGood, "duration: 5", "duration: 1e308")),
            "s.yaml:3: time.duration: must be at most 1e+07 s (10^9 ticks of time.dt = 0.01 s), "
            "got 1e+308");
  EXPECT_EQ(errorOf(replace(kGood, "duration: 5", "duration: 0.001")).rfind("s.yaml:3: time.duration: must be at least one time.dt", 0),
            0u);
  EXPECT_EQ(errorOf(replace(kGood, "duration: 5", "duration: 1e7")), "");  // 10^9 ticks: allowed
}

TEST(Scenario, GraphProblemsAreReported) {
  const std::string cyc = replace(replace(kGood, "trajectory: {type: circle, v: 1.0, w: 0.3}",
                                          "follow: {leader: 3, ell: 1.0, alpha: 0}"),
                                  "", "");
  const std::string e = errorOf(cyc);
  EXPECT_NE(e.find("formation"), std::string::npos) << e;
  EXPECT_NE(e.find("cycle"), std::string::npos) << e;
  const std::string three = errorOf(replace(kGood, "leaders: [1, 2]", "leaders: [1, 2, 2]"));
  EXPECT_NE(three.find("exactly 2 leaders, got 3"), std::string::npos) << three;
  const std::string unknown = errorOf(replace(kGood, "leader: 1,", "leader: 9,"));
  EXPECT_NE(unknown.find("edge 9 -> 2: leader 9 is not a robot"), std::string::npos) << unknown;
}

TEST(Scenario, MissingFileAndBrokenYaml) {
  EXPECT_THROW(scenario::loadScenario("/nonexistent/x.yaml"), core::InputError);
  const std::string e = errorOf("robots: [\n");
  EXPECT_EQ(e.rfind("s.yaml:", 0), 0u) << e;
  EXPECT_EQ(errorOf(""), "s.yaml:1: <top>: the file is empty");
}

TEST(Scenario, WaypointAndProfileTrajectories) {
  const std::string wp = replace(kGood, "trajectory: {type: circle, v: 1.0, w: 0.3}",
                                 "trajectory: {type: waypoints, v: 0.8, points: [[2, 0], [2, 2], [0, 2]]}");
  auto sc = scenario::parseScenario(wp, "s.yaml");
  ASSERT_EQ(sc.robot(1).trajectory->waypoints.size(), 3u);
  EXPECT_DOUBLE_EQ(sc.robot(1).trajectory->waypoints[1][1], 2.0);
  const std::string pf = replace(kGood, "trajectory: {type: circle, v: 1.0, w: 0.3}",
                                 "trajectory: {type: profile, points: [[0, 0.5, 0], [5, 1.0, 0.2]]}");
  EXPECT_EQ(scenario::parseScenario(pf).robot(1).trajectory->profile.size(), 2u);
  EXPECT_NE(errorOf(replace(pf, "[5, 1.0, 0.2]", "[0, 1.0, 0.2]")).find("times must increase"),
            std::string::npos);
  EXPECT_EQ(errorOf(replace(wp, "[2, 2]", "[2]")),
            "s.yaml:11: robots[0].trajectory.points[1]: expected [x, y]");
}

TEST(Scenario, StringLawOption) {
  // Off unless asked for; `true` takes the documented constants; a map sets
  // them, and a robot's law overrides the defaults' key by key.
  auto sc = scenario::parseScenario(kGood, "s.yaml");
  EXPECT_FALSE(sc.robot(2).law.string.on);
  const std::string text =
      replace(replace(kGood, "hgo: {eps: 0.01, model: false}}",
                      "hgo: {eps: 0.01, model: false}, string: {heading_lag: 1.5, headway: 0}}"),
              "law: {type: rsfb, switch: sign}", "law: {type: rsfb, switch: sign, string: false}");
  sc = scenario::parseScenario(text, "s.yaml");
  EXPECT_TRUE(sc.robot(3).law.string.on);
  EXPECT_DOUBLE_EQ(sc.robot(3).law.string.heading_lag, 1.5);
  EXPECT_DOUBLE_EQ(sc.robot(3).law.string.headway, 0.0);
  EXPECT_DOUBLE_EQ(sc.robot(3).law.string.turn_lag, control::StringConfig{}.turn_lag);
  EXPECT_FALSE(sc.robot(2).law.string.on);
  EXPECT_DOUBLE_EQ(sc.robot(2).law.string.heading_lag, 1.5);  // inherited, though off
  sc = scenario::parseScenario(replace(kGood, "model: false}}", "model: false}, string: true}"), "s.yaml");
  EXPECT_TRUE(sc.robot(3).law.string.on);
  EXPECT_DOUBLE_EQ(sc.robot(3).law.string.heading_lag, control::StringConfig{}.heading_lag);
}

TEST(Scenario, StringLawOptionErrors) {
  auto bad = [](const std::string& law) {
    return errorOf(replace(kGood, "model: false}}", "model: false}, string: " + law + "}"));
  };
  EXPECT_EQ(bad("{heading_lag: 0}"), "s.yaml:6: defaults.law.string.heading_lag: must be > 0, got 0.000000");
  EXPECT_EQ(bad("{turn_lag: -1}"), "s.yaml:6: defaults.law.string.turn_lag: must be > 0, got -1.000000");
  EXPECT_EQ(bad("{headway: -0.1}"), "s.yaml:6: defaults.law.string.headway: must be >= 0, got -0.100000");
  EXPECT_EQ(bad("{speed_memory: .nan}"), "s.yaml:6: defaults.law.string.speed_memory: must be a finite number, got .nan");
  EXPECT_EQ(bad("{lag: 1}"), "s.yaml:6: defaults.law.string.lag: unknown key");
  EXPECT_EQ(bad("maybe"), "s.yaml:6: defaults.law.string: expected true or false");
  EXPECT_EQ(bad("[1, 2]"),
            "s.yaml:6: defaults.law.string: expected true, false or a map {heading_lag, turn_lag, "
            "v_floor, min_lag, headway, speed_memory}");
}
