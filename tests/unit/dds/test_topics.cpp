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
  EXPECT_EQ(qos::status().livelinessLease, std::chrono::milliseconds(1000));
}

}  // namespace
}  // namespace visform::dds
