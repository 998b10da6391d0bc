// The scenario's `safety:` section: every follower's safety filter, on by
// default, and its errors as `file:line: field: reason`.

#include <string>

#include <gtest/gtest.h>

#include "visform/core/error.hpp"
#include "visform/scenario/scenario.hpp"

using namespace visform;

namespace {
const char* kBase = R"(name: two
time: {dt: 0.01, duration: 5}
robots:
  - {id: 1, pose: [0, 0, 0], trajectory: {type: line, v: 0.5}}
  - {id: 2, pose: [-1, 0, 0], follow: {leader: 1, ell: 1.0, alpha: 0}}
)";

std::string with(const std::string& section) { return std::string(kBase) + section + "\n"; }

std::string errorOf(const std::string& text) {
  try {
    scenario::parseScenario(text, "s.yaml");
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(SafetySection, OnByDefault) {
  const auto sc = scenario::parseScenario(kBase);
  EXPECT_TRUE(sc.safety.enabled);
  EXPECT_DOUBLE_EQ(sc.safety.distance, 0.55);
  EXPECT_DOUBLE_EQ(sc.safety.gamma, 2.0);
  EXPECT_DOUBLE_EQ(sc.safety.memory, 1.0);
}

TEST(SafetySection, EveryKey) {
  const auto sc =
      scenario::parseScenario(with("safety: {enabled: true, distance: 0.6, gamma: 3, memory: 0.5}"));
  EXPECT_TRUE(sc.safety.enabled);
  EXPECT_DOUBLE_EQ(sc.safety.distance, 0.6);
  EXPECT_DOUBLE_EQ(sc.safety.gamma, 3.0);
  EXPECT_DOUBLE_EQ(sc.safety.memory, 0.5);
  EXPECT_FALSE(scenario::parseScenario(with("safety: {enabled: false}")).safety.enabled);
  EXPECT_DOUBLE_EQ(scenario::parseScenario(with("safety: {memory: 0}")).safety.memory, 0.0);
}

TEST(SafetySection, ErrorsNameFileLineFieldAndReason) {
  EXPECT_EQ(errorOf(with("safety: {distance: 0}")),
            "s.yaml:6: safety.distance: must be > 0, got 0.000000");
  EXPECT_EQ(errorOf(with("safety: {gamma: -2}")), "s.yaml:6: safety.gamma: must be > 0, got -2.000000");
  EXPECT_EQ(errorOf(with("safety: {memory: -1}")), "s.yaml:6: safety.memory: must be >= 0, got -1.000000");
  EXPECT_EQ(errorOf(with("safety: {memory: 100}")), "s.yaml:6: safety.memory: must be at most 60 s");
  EXPECT_EQ(errorOf(with("safety: {enabled: maybe}")), "s.yaml:6: safety.enabled: expected true or false");
  EXPECT_EQ(errorOf(with("safety: {radius: 1}")), "s.yaml:6: safety.radius: unknown key");
  EXPECT_NE(errorOf(with("safety: 1")).find("s.yaml:6: safety"), std::string::npos);
}
