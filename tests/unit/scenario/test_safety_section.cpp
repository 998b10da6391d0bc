// The scenario's `safety:` section: every follower's safety filter, on by
// default, and its errors as `file:line: field: reason`.

#include <string>
#include <vector>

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
  EXPECT_DOUBLE_EQ(sc.safety.window, 2.0);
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
  EXPECT_DOUBLE_EQ(scenario::parseScenario(with("safety: {window: 0}")).safety.window, 0.0);
  EXPECT_EQ(errorOf(with("safety: {window: -1}")), "s.yaml:6: safety.window: must be >= 0, got -1.000000");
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

TEST(SafetySection, LeadersKey) {
  EXPECT_FALSE(scenario::parseScenario(kBase).safety.leaders);
  EXPECT_TRUE(scenario::parseScenario(with("safety: {leaders: true}")).safety.leaders);
  EXPECT_EQ(errorOf(with("safety: {leaders: 2}")), "s.yaml:6: safety.leaders: expected true or false");
}

// markers.faces: the sides that carry a marker (all eight: oncoming robots are seen).
TEST(SafetySection, MarkerFaces) {
  EXPECT_EQ(scenario::parseScenario(kBase).markers.faces, (std::vector<int>{2, 3, 4, 5, 6}));
  EXPECT_EQ(scenario::parseScenario(with("markers: {faces: [0, 1, 2, 3, 4, 5, 6, 7]}")).markers.faces,
            (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(errorOf(with("markers: {faces: [1.5]}")),
            "s.yaml:6: markers.faces: sides are whole numbers 0..7");
  EXPECT_EQ(errorOf(with("markers: {faces: [8]}")), "s.yaml:6: markers.faces: sides are whole numbers 0..7");
}
