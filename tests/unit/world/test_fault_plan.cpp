// FaultPlan: faults due per tick, restart policies in sim time, camera faults.
#include <gtest/gtest.h>

#include "visform/world/fault_plan.hpp"

using namespace visform;
using namespace visform::world;
using scenario::FaultAction;

namespace {

constexpr std::int64_t kS = 1'000'000'000;
constexpr std::int64_t kDt = 10'000'000;
const std::vector<std::string> kNames{"world",          "audit",         "robot1/controller",
                                      "robot2/controller", "robot2/vision", "robot2/camera"};

scenario::FaultSchedule schedule() {
  scenario::FaultSchedule s;
  scenario::FaultEntry kill;
  kill.at = 5.0;
  kill.target = "robot2/vision";
  kill.action = FaultAction::Kill;
  scenario::FaultEntry blind;
  blind.at = 2.0;
  blind.target = "robot2/camera";
  blind.action = FaultAction::Blind;
  blind.duration = 1.0;
  s.entries = {kill, blind};
  scenario::RestartPolicy p;
  p.pattern = "robot*/vision";
  p.delay = 0.5;
  p.max = 2;
  s.restart = {p};
  return s;
}

}  // namespace

TEST(FaultPlan, FaultsComeDueOnceAtTheirTick) {
  FaultPlan plan(schedule(), kNames, core::Rng(1), kDt, 20 * kS);
  EXPECT_TRUE(plan.takeDue(2 * kS - kDt).empty());
  const auto at2 = plan.takeDue(2 * kS);
  ASSERT_EQ(at2.size(), 1u);
  EXPECT_EQ(at2[0].action, FaultAction::Blind);
  EXPECT_TRUE(plan.takeDue(2 * kS).empty());
  const auto at5 = plan.takeDue(6 * kS);  // a late look still gets it
  ASSERT_EQ(at5.size(), 1u);
  EXPECT_EQ(at5[0].target, "robot2/vision");
}

TEST(FaultPlan, OnFailureRestartsAfterTheDelayAtMostMaxTimes) {
  FaultPlan plan(schedule(), kNames, core::Rng(1), kDt, 20 * kS);
  plan.takeDue(20 * kS);
  const auto first = plan.ended("robot2/vision", true, 5 * kS);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->at_ns, 5 * kS + 50 * kDt);
  EXPECT_EQ(first->action, FaultAction::Start);
  EXPECT_FALSE(plan.ended("robot2/vision", false, 6 * kS).has_value());  // a stop: on-failure only
  EXPECT_TRUE(plan.ended("robot2/vision", true, 7 * kS).has_value());
  EXPECT_FALSE(plan.ended("robot2/vision", true, 8 * kS).has_value());  // max 2
  EXPECT_FALSE(plan.ended("robot2/controller", true, 8 * kS).has_value());  // no policy
  EXPECT_EQ(plan.takeDue(20 * kS).size(), 2u);
}

TEST(FaultPlan, BlindAndDropSpellsApplyToTheirFramesOnly) {
  FaultPlan plan(schedule(), kNames, core::Rng(1), kDt, 20 * kS);
  for (const auto& f : plan.takeDue(2 * kS)) plan.beginCamera(f);
  EXPECT_EQ(plan.frame(2, 2 * kS - 3 * kDt), FrameFate::Normal);
  EXPECT_EQ(plan.frame(2, 2 * kS), FrameFate::Blind);
  EXPECT_EQ(plan.frame(2, 3 * kS), FrameFate::Normal);
  scenario::Fault drop;
  drop.at_ns = 4 * kS;
  drop.target = "robot2/camera";
  drop.action = FaultAction::Drop;
  drop.duration = 10.0;
  drop.fraction = 0.5;
  plan.beginCamera(drop);
  FaultPlan again(schedule(), kNames, core::Rng(1), kDt, 20 * kS);
  again.beginCamera(drop);
  int dropped = 0;
  for (int k = 0; k < 300; ++k) {
    const FrameFate a = plan.frame(2, 4 * kS + 3 * k * kDt);
    EXPECT_EQ(a, again.frame(2, 4 * kS + 3 * k * kDt));  // seeded: the same frames
    dropped += a == FrameFate::Drop;
  }
  EXPECT_GT(dropped, 110);
  EXPECT_LT(dropped, 190);
}

TEST(FaultPlan, ACampaignDrawsFromItsSeedFromNowOn) {
  FaultPlan a(scenario::FaultSchedule{}, kNames, core::Rng(1), kDt, 100 * kS);
  FaultPlan b(scenario::FaultSchedule{}, kNames, core::Rng(1), kDt, 100 * kS);
  scenario::FaultEntry e;
  e.every = 1.0;
  e.jitter = 0.4;
  e.until = 10.0;
  e.target = "robot*/*";
  scenario::RestartPolicy p;
  p.pattern = "robot*/*";
  p.max = 0;
  EXPECT_EQ(a.addCampaign(e, 9, 20 * kS, p), 11);
  b.addCampaign(e, 9, 20 * kS, p);
  const auto fa = a.takeDue(100 * kS), fb = b.takeDue(100 * kS);
  ASSERT_EQ(fa.size(), fb.size());
  for (std::size_t i = 0; i < fa.size(); ++i) {
    EXPECT_EQ(fa[i].at_ns, fb[i].at_ns);
    EXPECT_EQ(fa[i].target, fb[i].target);
    EXPECT_GE(fa[i].at_ns, 20 * kS);
    EXPECT_LE(fa[i].at_ns, 30 * kS);
  }
  for (int k = 0; k < 10; ++k) EXPECT_TRUE(a.ended("robot2/vision", true, 30 * kS).has_value());
}
