#include <gtest/gtest.h>

#include "visform/dds/qos.hpp"
#include "visform/dds/topics.hpp"

namespace visform::dds {
namespace {

TEST(Topics, NamesFollowDesign) {
  EXPECT_EQ(topics::image(3), "rt/robot3/camera/image_raw");
  EXPECT_EQ(topics::cameraInfo(3), "rt/robot3/camera/camera_info");
  EXPECT_EQ(topics::pan(3), "rt/robot3/camera/pan");
  EXPECT_EQ(topics::odom(12), "rt/robot12/odom");
  EXPECT_EQ(topics::observations(1), "rt/robot1/observations");
  EXPECT_EQ(topics::cmdVel(1), "rt/robot1/cmd_vel");
  EXPECT_EQ(topics::status(0), "rt/robot0/status");
  EXPECT_EQ(topics::kClock, "rt/clock");
  EXPECT_EQ(topics::kGroundTruth, "rt/world/ground_truth");
}

TEST(Topics, RobotOfTopic) {
  EXPECT_EQ(topics::robotOfTopic("rt/robot12/odom"), 12);
  EXPECT_EQ(topics::robotOfTopic(topics::image(7)), 7);
  EXPECT_EQ(topics::robotOfTopic("rt/clock"), std::nullopt);
  EXPECT_EQ(topics::robotOfTopic("rt/world/ground_truth"), std::nullopt);
  EXPECT_EQ(topics::robotOfTopic("rt/robot/odom"), std::nullopt);
  EXPECT_EQ(topics::robotOfTopic("rt/robot3x/odom"), std::nullopt);
  EXPECT_EQ(topics::robotOfTopic("rt/robot03/odom"), std::nullopt);
  EXPECT_EQ(topics::robotOfTopic("robot3/odom"), std::nullopt);
}

TEST(Topics, Participants) {
  EXPECT_EQ(topics::robotParticipantName(2, "vision"), "robot2/vision");
  EXPECT_EQ(topics::robotPartition(2), "robot2");
  EXPECT_EQ(topics::robotOfParticipant("robot2/vision"), 2);
  EXPECT_EQ(topics::robotOfParticipant("robot2"), std::nullopt);
  EXPECT_EQ(topics::robotOfParticipant("world"), std::nullopt);
  EXPECT_EQ(topics::robotOfParticipant("robotx/vision"), std::nullopt);
}

TEST(QosPresets, MatchDesignTable) {
  EXPECT_EQ(qos::clock().reliability, Qos::Reliability::Reliable);
  EXPECT_EQ(qos::clock().depth, 1);
  EXPECT_EQ(qos::image(false).reliability, Qos::Reliability::BestEffort);
  EXPECT_EQ(qos::image(false).depth, 1);
  EXPECT_EQ(qos::image(true).reliability, Qos::Reliability::Reliable);
  EXPECT_EQ(qos::cameraInfo().durability, Qos::Durability::TransientLocal);
  EXPECT_EQ(qos::cmdVel().depth, 1);
  // Per-tick topics: best effort (the lockstep world resends odometry).
  EXPECT_EQ(qos::odom().reliability, Qos::Reliability::BestEffort);
  EXPECT_EQ(qos::cmdVel().reliability, Qos::Reliability::BestEffort);
  EXPECT_EQ(qos::observations().reliability, Qos::Reliability::Reliable);
  EXPECT_EQ(qos::status().liveliness_lease, std::chrono::milliseconds(1000));
  EXPECT_FALSE(qos::image(false).prompt_repair);
  EXPECT_FALSE(qos::pan().prompt_repair);
}

TEST(QosPresets, LossyLinksRepairFramesAndPanPromptly) {
  // Realtime frames go reliable keep-last 1 (a best-effort frame of ~210
  // packets is lost whenever one of them is), repaired at once.
  const Qos rt = qos::image(false, true);
  EXPECT_EQ(rt.reliability, Qos::Reliability::Reliable);
  EXPECT_EQ(rt.depth, 1);
  EXPECT_TRUE(rt.prompt_repair);
  EXPECT_GT(rt.heartbeat_period.count(), 0);
  EXPECT_LT(rt.heartbeat_period, std::chrono::milliseconds(30)) << "within a camera period";
  EXPECT_EQ(qos::image(true, true).depth, 2);
  EXPECT_TRUE(qos::pan(true).prompt_repair);
}

}  // namespace
}  // namespace visform::dds

#include "visform/dds/isolation.hpp"

namespace visform::dds {
namespace {

TEST(Isolation, OwnTopicsAndClockAreAllowed) {
  const std::vector<std::string> own{"robot2"};
  EXPECT_EQ(isolationViolation("robot2/vision", "rt/robot2/camera/image_raw", own), std::nullopt);
  EXPECT_EQ(isolationViolation("robot2/controller", "rt/robot2/cmd_vel", own), std::nullopt);
  EXPECT_EQ(isolationViolation("robot2/controller", "rt/clock", own), std::nullopt);
}

TEST(Isolation, OtherRobotsTopicIsCaught) {
  const auto r = isolationViolation("robot2/vision", "rt/robot1/observations", {"robot2"});
  ASSERT_TRUE(r.has_value());
  EXPECT_NE(r->find("robot1"), std::string::npos) << *r;
  // robot1 vs robot12: a prefix is not the same robot.
  EXPECT_TRUE(isolationViolation("robot1/vision", "rt/robot12/odom", {"robot1"}).has_value());
}

TEST(Isolation, GroundTruthAndForeignTopicsAndPartitions) {
  EXPECT_TRUE(isolationViolation("robot3/controller", "rt/world/ground_truth", {"robot3"}).has_value());
  EXPECT_TRUE(isolationViolation("robot3/controller", "rt/chatter", {"robot3"}).has_value());
  EXPECT_TRUE(isolationViolation("robot3/controller", "rt/robot3/odom", {"robot*"}).has_value());
  EXPECT_TRUE(isolationViolation("robot3/controller", "rt/robot3/odom", {}).has_value());
  EXPECT_TRUE(isolationViolation("robot3/controller", "rt/robot3/odom", {"robot3", "robot4"}).has_value());
}

TEST(Isolation, NonRobotParticipantsAreFree) {
  EXPECT_EQ(isolationViolation("world", "rt/world/ground_truth", {"world"}), std::nullopt);
  EXPECT_EQ(isolationViolation("world", "rt/robot1/cmd_vel", {"robot1"}), std::nullopt);
  EXPECT_EQ(isolationViolation("audit", "rt/robot7/status", {}), std::nullopt);
}

}  // namespace
}  // namespace visform::dds

#include <cstdlib>

#include "visform/core/error.hpp"
#include "visform/dds/domain.hpp"

namespace visform::dds {
namespace {

TEST(LossyLinks, FromTheEnvironment) {
  ::unsetenv("VISFORM_DDS_LOSSY");
  EXPECT_FALSE(lossyLinksFromEnv());
  ::setenv("VISFORM_DDS_LOSSY", "1", 1);
  EXPECT_TRUE(lossyLinksFromEnv());
  ::setenv("VISFORM_DDS_LOSSY", "0", 1);
  EXPECT_FALSE(lossyLinksFromEnv());
  ::setenv("VISFORM_DDS_LOSSY", "yes", 1);
  EXPECT_THROW(lossyLinksFromEnv(), core::InputError);
  ::unsetenv("VISFORM_DDS_LOSSY");
}

}  // namespace
}  // namespace visform::dds
