// The visform-controller process against a world played by this test: one
// cmd_vel per tick of odometry, and the same command again when the world
// repeats a tick (odometry and cmd_vel are best effort: the lockstep world
// sends a tick's odometry again while its command is missing).
#include <geometry_msgs/msg/TwistStampedPubSubTypes.h>
#include <gtest/gtest.h>
#include <nav_msgs/msg/OdometryPubSubTypes.h>
#include <visform/msg/ObservationsPubSubTypes.h>

#include <chrono>
#include <cmath>
#include <optional>
#include <string>

#include "../service_process.hpp"
#include "test_match.hpp"
#include "visform/dds/odometry.hpp"
#include "visform/dds/participant.hpp"
#include "visform/dds/time.hpp"
#include "visform/dds/topics.hpp"

namespace visform {
namespace {

using std::chrono::milliseconds;
using Twist = geometry_msgs::msg::dds_::TwistStamped_;

// 160-169: free of the integration tests (60-155) and test_dds (170-229).
// One fixed domain per test: ctest runs them at once, and on a shared domain
// one test's controller answers the other's world.

// Robot k's controller process and the world played by this test.
struct PlayedWorld {
  PlayedWorld(int robot, int domain)
      : controller("visform-controller", robot, "tests/integration/world/three.yaml", domain),
        world(options(robot, domain)),
        odom(world.makeWriter<nav_msgs::msg::dds_::Odometry_PubSubType>(dds::topics::odom(robot),
                                                                dds::qos::odom())),
        cmd(world.makeReader<geometry_msgs::msg::dds_::TwistStamped_PubSubType>(
            dds::topics::cmdVel(robot), dds::qos::cmdVel())) {}
  static dds::ParticipantOptions options(int robot, int domain) {
    dds::ParticipantOptions o = dds::namedOptions("world", {dds::topics::robotPartition(robot)});
    o.domain = domain;
    o.profile_file.clear();
    return o;
  }
  // Odometry and cmd_vel matched on this side.
  bool matched() {
    return odom.waitForReaders(1, milliseconds(10000)) && cmd.waitForWriters(1, milliseconds(10000));
  }
  // The first tick's answer. Odometry is best effort, and whether the
  // controller's reader has matched our writer cannot be seen from this
  // process: the tick is sent again until answered, as the world does.
  std::optional<Twist> firstAnswer(std::int64_t stamp_ns) {
    return dds::test::untilAnswered(
        [&] { odom.write(dds::makeOdometry(2, {stamp_ns, 0.0, 0.0}, {})); },
        [&](milliseconds wait) { return cmd.waitForSample(wait); }, milliseconds(10000));
  }
  test::ServiceProcess controller;
  dds::Participant world;
  dds::Writer<nav_msgs::msg::dds_::Odometry_PubSubType> odom;
  dds::Reader<geometry_msgs::msg::dds_::TwistStamped_PubSubType> cmd;
};

TEST(ControllerService, AnswersEachTickAndARepeatedTickWithTheSameCommand) {
  PlayedWorld w(1, 160);
  ASSERT_TRUE(w.controller.started());
  ASSERT_TRUE(w.matched());

  // Tick `stamp_ns`'s answer; answers to firstAnswer's repeated sends of an
  // earlier tick may still come, and are skipped.
  auto tick = [&](std::int64_t stamp_ns) -> std::optional<Twist> {
    EXPECT_TRUE(w.odom.write(dds::makeOdometry(2, {stamp_ns, 0.0, 0.0}, {})));
    const auto end = std::chrono::steady_clock::now() + milliseconds(3000);
    while (auto a = w.cmd.waitForSample(end - std::chrono::steady_clock::now()))
      if (dds::toNanoseconds(a->header().stamp()) == stamp_ns) return a;
    return std::nullopt;
  };
  const std::optional<Twist> first = w.firstAnswer(0);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(dds::toNanoseconds(first->header().stamp()), 0);
  // The leader follows its circle (v 0.5, w 0.2), from rest: a finite command.
  EXPECT_TRUE(std::isfinite(first->twist().linear().x()));

  const std::optional<Twist> again = tick(0);
  ASSERT_TRUE(again.has_value()) << "no answer to a repeated tick";
  EXPECT_EQ(dds::toNanoseconds(again->header().stamp()), 0);
  EXPECT_EQ(again->twist().linear().x(), first->twist().linear().x());
  EXPECT_EQ(again->twist().angular().z(), first->twist().angular().z());

  const std::optional<Twist> next = tick(10'000'000);
  ASSERT_TRUE(next.has_value());
  EXPECT_EQ(dds::toNanoseconds(next->header().stamp()), 10'000'000);
  // An older tick is not answered.
  ASSERT_TRUE(w.odom.write(dds::makeOdometry(2, {0, 0.0, 0.0}, {})));
  EXPECT_FALSE(w.cmd.waitForSample(milliseconds(300)).has_value());
  EXPECT_EQ(w.controller.stop(), 0);
}

// A follower's controller has no cmd_vel writer until its vision service's
// observations writer has matched (up to dds::qos::kFirstAnswerWait), so the
// world's start-up check, which waits for cmd_vel, covers that discovery;
// a SIGTERM during the wait ends it at once, not after the wait (the
// launcher SIGKILLs what has not stopped within 5 s).
TEST(ControllerService, StopsAtOnceWhileWaitingForItsVisionService) {
  PlayedWorld w(2, 161);
  ASSERT_TRUE(w.controller.started());
  ASSERT_TRUE(w.odom.waitForReaders(1, milliseconds(10000)));
  // No vision service runs: no cmd_vel writer for the world to find.
  EXPECT_FALSE(w.cmd.waitForWriters(1, milliseconds(1500)));
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(w.controller.stop(), 0);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, milliseconds(2000));
}

// Once its vision service's writer is there (played by the test), the
// follower's cmd_vel writer appears and it answers odometry.
TEST(ControllerService, AFollowersCmdVelAppearsOnceItsVisionIsThere) {
  PlayedWorld w(2, 162);
  ASSERT_TRUE(w.controller.started());
  ASSERT_TRUE(w.odom.waitForReaders(1, milliseconds(10000)));
  EXPECT_FALSE(w.cmd.waitForWriters(1, milliseconds(500)));
  dds::ParticipantOptions o = dds::namedOptions("vision", {dds::topics::robotPartition(2)});
  o.domain = w.world.domain();
  o.profile_file.clear();
  dds::Participant vision(o);
  auto observations = vision.makeWriter<visform::msg::ObservationsPubSubType>(
      dds::topics::observations(2), dds::qos::observations());
  ASSERT_TRUE(w.cmd.waitForWriters(1, milliseconds(10000)));
  // Not a camera tick: no frame to wait for.
  EXPECT_TRUE(w.firstAnswer(10'000'000).has_value());
  EXPECT_EQ(w.controller.stop(), 0);
}

}  // namespace
}  // namespace visform
