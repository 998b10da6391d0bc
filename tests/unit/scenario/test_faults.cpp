// The scenario's `faults:` and `restart:` sections: validation
// (file:line: field: reason) and the expansion of random entries from the
// seeded generator.
#include <algorithm>
#include <string>

#include <gtest/gtest.h>

#include "visform/core/error.hpp"
#include "visform/scenario/scenario.hpp"

using namespace visform;

namespace {

const char* kRobots = R"(name: f
seed: 3
time: {dt: 0.01, duration: 30}
robots:
  - {id: 1, pose: [0, 0, 0], trajectory: {type: line, v: 0.5}}
  - {id: 2, pose: [-2, -1, 0], follow: {leader: 1, ell: 2.0, alpha_deg: 45}}
  - {id: 3, pose: [-2, 1, 0], follow: {leader: 1, ell: 2.0, alpha_deg: -45}}
)";

std::string errorOf(const std::string& faults) {
  try {
    scenario::parseScenario(std::string(kRobots) + faults, "s.yaml");
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

scenario::Scenario parse(const std::string& faults) {
  return scenario::parseScenario(std::string(kRobots) + faults, "s.yaml");
}

}  // namespace

TEST(Faults, ReadsEveryKindOfEntryAndThePolicies) {
  const auto sc = parse(R"(faults:
  - {at: 5.0, target: robot2/vision, action: kill}
  - {at: 6.0, target: robot2/vision, action: start}
  - {at: 8.0, target: robot3/controller, action: pause, duration: 1.5}
  - {at: 9.0, target: robot3/camera, action: blind, duration: 2}
  - {at: 9.0, target: robot2/camera, action: drop, fraction: 0.5, duration: 3}
  - {at: 12.0, target: world, action: kill}
  - {every: 4.0, jitter: 1.0, from: 2, until: 28, target: "robot*/vision", pick: one, action: kill}
restart:
  "robot*/vision": {policy: on-failure, delay: 0.5, max: 3}
  "robot*/controller": {policy: always}
)");
  ASSERT_EQ(sc.faults.entries.size(), 7u);
  EXPECT_EQ(sc.faults.entries[2].action, scenario::FaultAction::Pause);
  EXPECT_DOUBLE_EQ(sc.faults.entries[2].duration, 1.5);
  EXPECT_DOUBLE_EQ(sc.faults.entries[4].fraction, 0.5);
  EXPECT_FALSE(sc.faults.entries[6].at.has_value());
  EXPECT_EQ(sc.faults.entries[6].line, 15);
  ASSERT_EQ(sc.faults.restart.size(), 2u);
  EXPECT_EQ(sc.faults.restart[1].when, scenario::RestartWhen::Always);
  EXPECT_EQ(sc.faults.restart[0].max, 3);
}

TEST(Faults, BadEntriesAreFileLineFieldReason) {
  EXPECT_EQ(errorOf("faults:\n  - {at: 5.0, target: robot2/vision, action: explode}\n"),
            "s.yaml:9: faults[0].action: 'explode' is not one of kill, stop, start, restart, pause, "
            "resume, blind, drop");
  EXPECT_NE(errorOf("faults:\n  - {at: 5.0, target: robot1/vision, action: kill}\n")
                .find("s.yaml:9: faults[0].target: 'robot1/vision' matches nothing"),
            std::string::npos);  // a formation leader runs no vision
  EXPECT_NE(errorOf("faults:\n  - {at: 5.0, target: robot2/controller, action: pause}\n")
                .find("faults[0].duration: missing"),
            std::string::npos);
  EXPECT_NE(errorOf("faults:\n  - {at: 50, target: robot2/controller, action: kill}\n")
                .find("faults[0].at: is not before the run's end"),
            std::string::npos);
  EXPECT_NE(errorOf("faults:\n  - {target: robot2/controller, action: kill}\n")
                .find("needs exactly one of 'at' (once) or 'every'"),
            std::string::npos);
  EXPECT_NE(errorOf("faults:\n  - {every: 1, jitter: 1, target: robot2/controller, action: kill}\n")
                .find("faults[0].jitter: must be less than 'every'"),
            std::string::npos);
  EXPECT_NE(errorOf("faults:\n  - {at: 1, target: world, action: start}\n").find("matches nothing"),
            std::string::npos);  // the world is never started or paused
  EXPECT_NE(errorOf("faults:\n  - {at: 1, target: robot2/camera, action: drop, fraction: 2, duration: 1}\n")
                .find("faults[0].fraction: must be in (0, 1]"),
            std::string::npos);
  EXPECT_NE(errorOf("faults:\n  - {at: 1, target: robot2/camera, action: kill}\n").find("matches nothing"),
            std::string::npos);  // a camera is no process
  EXPECT_NE(errorOf("faults:\n  - {at: 1, target: robot2/vision, action: kill, colour: red}\n")
                .find("faults[0].colour: unknown key"),
            std::string::npos);
  EXPECT_NE(errorOf("restart:\n  \"robot9/*\": {policy: on-failure}\n").find("s.yaml:9: restart.robot9/*"),
            std::string::npos);
  EXPECT_NE(errorOf("restart:\n  \"robot*/vision\": {policy: sometimes}\n")
                .find("restart.robot*/vision.policy: 'sometimes' is not one of no, on-failure, always"),
            std::string::npos);
}

TEST(Faults, MatchTargetIsAShellGlob) {
  EXPECT_TRUE(scenario::matchTarget("robot*/vision", "robot12/vision"));
  EXPECT_TRUE(scenario::matchTarget("robot?/*", "robot2/controller"));
  EXPECT_FALSE(scenario::matchTarget("robot?/*", "robot12/controller"));
  EXPECT_FALSE(scenario::matchTarget("robot*/vision", "robot2/controller"));
  EXPECT_TRUE(scenario::matchTarget("*", "world"));
}

TEST(Faults, RandomEntriesRepeatWithTheSeedAndStayInTheirWindow) {
  const auto sc = parse(R"(faults:
  - {every: 2.0, jitter: 0.5, from: 2, until: 28, target: "robot*/*", pick: one, action: kill}
  - {at: 3.004, target: robot2/controller, action: stop}
)");
  const auto names = scenario::faultTargets(sc);
  const auto a = scenario::expandFaults(sc.faults.entries, names, core::Rng(7), 10'000'000,
                                        30'000'000'000);
  const auto b = scenario::expandFaults(sc.faults.entries, names, core::Rng(7), 10'000'000,
                                        30'000'000'000);
  const auto c = scenario::expandFaults(sc.faults.entries, names, core::Rng(8), 10'000'000,
                                        30'000'000'000);
  ASSERT_EQ(a.size(), 15u);  // 2, 4, ..., 28, and the stop
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].at_ns, b[i].at_ns);
    EXPECT_EQ(a[i].target, b[i].target);
    differs = differs || a[i].at_ns != c[i].at_ns || a[i].target != c[i].target;
    EXPECT_EQ(a[i].at_ns % 10'000'000, 0);  // on a tick
    if (i > 0) {
      EXPECT_LE(a[i - 1].at_ns, a[i].at_ns);
    }
    EXPECT_GE(a[i].at_ns, 2'000'000'000);
    EXPECT_LE(a[i].at_ns, 28'000'000'000);
    if (a[i].action == scenario::FaultAction::Kill) {
      EXPECT_TRUE(a[i].target.find("/vision") != std::string::npos ||
                  a[i].target.find("/controller") != std::string::npos)
          << a[i].target;  // robot*/* matches no camera for kill
    }
  }
  EXPECT_TRUE(differs);
  // at 3.004 s: the first tick whose clock passed it.
  const auto stop = std::find_if(a.begin(), a.end(), [](const auto& f) {
    return f.action == scenario::FaultAction::Stop;
  });
  ASSERT_NE(stop, a.end());
  EXPECT_EQ(stop->at_ns, 3'010'000'000);
}
