// Two participants in one process exchange samples over the project transport
// (SHM + UDPv4 on 127.0.0.1), in this process's own domain (test_domain.hpp).
#include <gtest/gtest.h>

#include <geometry_msgs/msg/TwistStampedPubSubTypes.h>
#include <sensor_msgs/msg/CameraInfoPubSubTypes.h>
#include <sensor_msgs/msg/ImagePubSubTypes.h>
#include <visform/msg/ObservationsPubSubTypes.h>
#include <visform/msg/ServiceStatusPubSubTypes.h>

#include <chrono>
#include <thread>

#include "visform/dds/participant.hpp"
#include "visform/dds/time.hpp"
#include "test_domain.hpp"
#include "test_match.hpp"
#include "visform/dds/topics.hpp"

namespace visform::dds {
namespace {

using std::chrono::milliseconds;
using TwistType = geometry_msgs::msg::dds_::TwistStamped_PubSubType;
constexpr auto kMatch = milliseconds(5000);

ParticipantOptions options(const std::string& name, int robot, int domain) {
  ParticipantOptions o = robotOptions(robot, name);
  o.domain = domain;
  o.profile_file.clear();
  return o;
}

geometry_msgs::msg::dds_::TwistStamped_ twist(double v, double w, std::int64_t ns) {
  geometry_msgs::msg::dds_::TwistStamped_ m;
  m.header().stamp(toTime(ns));
  m.twist().linear().x(v);
  m.twist().angular().z(w);
  return m;
}

TEST(PubSub, ReliableCommandsArriveInOrder) {
  Participant a(options("controller", 1, test::domain()));
  Participant b(options("world_side", 1, test::domain()));
  EXPECT_EQ(a.name(), "robot1/controller");
  auto w = a.makeWriter<TwistType>(topics::cmdVel(1), qos::observations());
  auto r = b.makeReader<TwistType>(topics::cmdVel(1), qos::observations());
  ASSERT_TRUE(test::matchedBothWays(w, r, kMatch));
  EXPECT_FALSE(r.take().has_value());
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(w.write(twist(0.1 * i, -0.2 * i, 10'000'000LL * i)));
  for (int i = 0; i < 5; ++i) {
    auto m = r.waitForSample(milliseconds(2000));
    ASSERT_TRUE(m.has_value()) << i;
    EXPECT_DOUBLE_EQ(m->twist().linear().x(), 0.1 * i);
    EXPECT_DOUBLE_EQ(m->twist().angular().z(), -0.2 * i);
    EXPECT_EQ(toNanoseconds(m->header().stamp()), 10'000'000LL * i);
  }
}

TEST(PubSub, WaitForSampleTimesOut) {
  Participant a(options("vision", 1, test::domain()));
  auto r = a.makeReader<TwistType>(topics::cmdVel(1), qos::cmdVel());
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(r.waitForSample(milliseconds(100)).has_value());
  const auto dt = std::chrono::steady_clock::now() - t0;
  EXPECT_GE(dt, milliseconds(95));
  EXPECT_LT(dt, milliseconds(1500));
}

TEST(PubSub, PartitionsIsolateRobots) {
  // robot2's reader on robot1's topic name never matches robot1's writer.
  Participant a(options("vision", 1, test::domain()));
  Participant b(options("controller", 2, test::domain()));
  auto w = a.makeWriter<TwistType>(topics::cmdVel(1), qos::cmdVel());
  auto r = b.makeReader<TwistType>(topics::cmdVel(1), qos::cmdVel());
  // A world-like reader that joins robot1's partition explicitly does match.
  Participant c([] {
    ParticipantOptions o = namedOptions("world", {"world"});
    o.domain = test::domain();
    return o;
  }());
  auto rw = c.makeReader<TwistType>(topics::cmdVel(1), qos::cmdVel(), {topics::robotPartition(1)});
  ASSERT_TRUE(test::matchedBothWays(w, rw, kMatch));
  ASSERT_TRUE(w.write(twist(1.0, 0.0, 1)));
  EXPECT_TRUE(rw.waitForSample(milliseconds(2000)).has_value());
  EXPECT_FALSE(r.waitForSample(milliseconds(300)).has_value());
  EXPECT_EQ(r.matchedWriters(), 0);
}

TEST(PubSub, FullRgbFrameArrives) {
  using ImageType = sensor_msgs::msg::dds_::Image_PubSubType;
  Participant world([] {
    ParticipantOptions o = namedOptions("world", {"world"});
    o.domain = test::domain();
    return o;
  }());
  Participant vision(options("vision", 4, test::domain()));
  auto w = world.makeWriter<ImageType>(topics::image(4), qos::image(true), {topics::robotPartition(4)});
  auto r = vision.makeReader<ImageType>(topics::image(4), qos::image(true));
  ASSERT_TRUE(test::matchedBothWays(w, r, kMatch));
  sensor_msgs::msg::dds_::Image_ img;
  img.width(640);
  img.height(480);
  img.encoding("rgb8");
  img.step(640 * 3);
  img.data().resize(640u * 480u * 3u);
  for (int frame = 0; frame < 3; ++frame) {
    for (std::size_t i = 0; i < img.data().size(); ++i)
      img.data()[i] = static_cast<std::uint8_t>((i * 7 + static_cast<std::size_t>(frame)) & 0xff);
    img.header().frame_id("robot4/camera");
    ASSERT_TRUE(w.write(img));
    auto got = r.waitForSample(milliseconds(3000));
    ASSERT_TRUE(got.has_value()) << "frame " << frame;
    EXPECT_EQ(got->data().size(), 921'600u);
    EXPECT_EQ(got->data(), img.data());
    EXPECT_EQ(got->encoding(), "rgb8");
  }
}

TEST(PubSub, FullRgbFramesOverUdpOnly) {
  // The multi-host path: no shared memory, UDPv4 on 127.0.0.1, frames fragmented.
  using ImageType = sensor_msgs::msg::dds_::Image_PubSubType;
  auto udpOnly = [](ParticipantOptions o) {
    o.domain = test::domain();
    o.transport.shared_memory = false;
    return o;
  };
  Participant world(udpOnly(namedOptions("world", {"world"})));
  Participant vision(udpOnly(options("vision", 5, test::domain())));
  auto w = world.makeWriter<ImageType>(topics::image(5), qos::image(true), {topics::robotPartition(5)});
  auto r = vision.makeReader<ImageType>(topics::image(5), qos::image(true));
  ASSERT_TRUE(test::matchedBothWays(w, r, kMatch));
  sensor_msgs::msg::dds_::Image_ img;
  img.width(640);
  img.height(480);
  img.encoding("rgb8");
  img.data().resize(640u * 480u * 3u);
  for (int frame = 0; frame < 5; ++frame) {
    for (std::size_t i = 0; i < img.data().size(); i += 997) img.data()[i] = static_cast<std::uint8_t>(frame + i);
    img.header().stamp(toTime(frame * 30'000'000LL));
    ASSERT_TRUE(w.write(img));
    auto got = r.waitForSample(milliseconds(3000));
    ASSERT_TRUE(got.has_value()) << "frame " << frame;
    EXPECT_EQ(got->data(), img.data());
    EXPECT_EQ(toNanoseconds(got->header().stamp()), frame * 30'000'000LL);
  }
}

TEST(PubSub, CameraInfoReachesLateJoiner) {
  using InfoType = sensor_msgs::msg::dds_::CameraInfo_PubSubType;
  Participant world([] {
    ParticipantOptions o = namedOptions("world", {"world"});
    o.domain = test::domain();
    return o;
  }());
  auto w = world.makeWriter<InfoType>(topics::cameraInfo(2), qos::cameraInfo(), {topics::robotPartition(2)});
  sensor_msgs::msg::dds_::CameraInfo_ info;
  info.width(640);
  info.height(480);
  info.k()[0] = 525.0;
  info.distortion_model("plumb_bob");
  ASSERT_TRUE(w.write(info));
  Participant vision(options("vision", 2, test::domain()));  // joins after the write
  auto r = vision.makeReader<InfoType>(topics::cameraInfo(2), qos::cameraInfo());
  auto got = r.waitForSample(milliseconds(5000));
  ASSERT_TRUE(got.has_value());
  EXPECT_DOUBLE_EQ(got->k()[0], 525.0);
  EXPECT_EQ(got->width(), 640u);
}

TEST(PubSub, ObservationsSequence) {
  using ObsType = visform::msg::ObservationsPubSubType;
  Participant vision(options("vision", 3, test::domain()));
  Participant controller(options("controller", 3, test::domain()));
  auto w = vision.makeWriter<ObsType>(topics::observations(3), qos::observations());
  auto r = controller.makeReader<ObsType>(topics::observations(3), qos::observations());
  ASSERT_TRUE(test::matchedBothWays(w, r, kMatch));
  visform::msg::Observations obs;
  obs.observer(3);
  obs.frame_seq(17);
  visform::msg::RobotObservation seen;
  seen.robot_id(1);
  seen.ell(1.25);
  seen.alpha(-0.3);
  seen.covariance()[8] = 0.01;
  seen.faces({2, 3});
  obs.robots().push_back(seen);
  ASSERT_TRUE(w.write(obs));
  visform::msg::Observations empty;
  empty.frame_seq(18);
  ASSERT_TRUE(w.write(empty));
  auto a = r.waitForSample(milliseconds(2000));
  auto b = r.waitForSample(milliseconds(2000));
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->robots().size(), 1u);
  EXPECT_EQ(a->frame_seq(), 17u);
  EXPECT_DOUBLE_EQ(a->robots()[0].ell(), 1.25);
  EXPECT_EQ(a->robots()[0].faces().size(), 2u);
  EXPECT_DOUBLE_EQ(a->robots()[0].covariance()[8], 0.01);
  EXPECT_EQ(b->frame_seq(), 18u);
  EXPECT_TRUE(b->robots().empty());
}

TEST(PubSub, StatusLivelinessFollowsWrites) {
  // qos::status(): liveliness manual by topic, 1 s lease. A writer that keeps
  // writing stays alive; one that stops writing (its loop stalled; the
  // participant is still up) is noticed after the lease.
  Participant a(options("controller", 1, test::domain()));
  Participant b(options("launcher_side", 1, test::domain()));
  auto w = a.makeWriter<visform::msg::ServiceStatusPubSubType>(topics::status(1), qos::status());
  auto r = b.makeReader<visform::msg::ServiceStatusPubSubType>(topics::status(1), qos::status());
  ASSERT_TRUE(test::matchedBothWays(w, r, kMatch));
  visform::msg::ServiceStatus s;
  s.service("controller");
  const auto until = [](auto pred, milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (!pred() && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(milliseconds(20));
    return pred();
  };
  for (int i = 0; i < 8; ++i) {  // 1.6 s of writes every 0.2 s
    s.heartbeat(static_cast<std::uint32_t>(i));
    ASSERT_TRUE(w.write(s));
    std::this_thread::sleep_for(milliseconds(200));
  }
  EXPECT_EQ(r.aliveWriters(), 1);
  EXPECT_EQ(r.takeAll().size() > 0, true);
  // No writes: lost within the lease (1 s) plus slack, the writer still matched.
  EXPECT_TRUE(until([&] { return r.aliveWriters() == 0; }, milliseconds(2500)));
  EXPECT_EQ(r.matchedWriters(), 1);
  // A write revives it.
  ASSERT_TRUE(w.write(s));
  EXPECT_TRUE(until([&] { return r.aliveWriters() == 1; }, milliseconds(2000)));
}

TEST(PubSub, TopicTypeNamesAreRos2) {
  EXPECT_EQ(std::string(TwistType().getName()), "geometry_msgs::msg::dds_::TwistStamped_");
  EXPECT_EQ(std::string(sensor_msgs::msg::dds_::Image_PubSubType().getName()), "sensor_msgs::msg::dds_::Image_");
  EXPECT_EQ(std::string(visform::msg::ServiceStatusPubSubType().getName()), "visform::msg::ServiceStatus");
}

}  // namespace
}  // namespace visform::dds
