// The visform-vision process against a world played by this test: a frame
// whose header does not match its bytes is answered as one with nothing seen
// (observations and pan command for its tick, so a lockstep world goes on),
// and the service keeps answering good frames after it.
#include <gtest/gtest.h>
#include <sensor_msgs/msg/CameraInfoPubSubTypes.h>
#include <sensor_msgs/msg/ImagePubSubTypes.h>
#include <visform/msg/ObservationsPubSubTypes.h>
#include <visform/msg/PanPubSubTypes.h>

#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <thread>

#include "../service_process.hpp"
#include "face_scene.hpp"
#include "test_match.hpp"
#include "visform/dds/participant.hpp"
#include "visform/dds/time.hpp"
#include "visform/dds/topics.hpp"

namespace visform {
namespace {

using std::chrono::milliseconds;

// 156-159: free of the integration tests (60-155), test_controller_service
// (160-169) and test_dds (170-229); Fast DDS's ports allow domains up to 232.
// One fixed domain per test: ctest runs them at once, and on a shared domain
// one test's vision service answers the other's frames.
constexpr int kWrongSizedDomain = 156;
constexpr int kRealtimeWindowDomain = 157;
constexpr int kFixedCameraDomain = 158;

// The participant that plays the world for robot 2's vision service.
dds::ParticipantOptions playedWorldOptions(int domain) {
  dds::ParticipantOptions o = dds::namedOptions("world", {dds::topics::robotPartition(2)});
  o.domain = domain;
  o.profile_file.clear();
  return o;
}

// A mono8 frame of one grey (nothing to see), unstamped.
sensor_msgs::msg::dds_::Image_ grayFrame(std::uint32_t width, std::uint32_t height) {
  sensor_msgs::msg::dds_::Image_ m;
  m.width(width);
  m.height(height);
  m.step(width);
  m.encoding("mono8");
  m.data(std::vector<std::uint8_t>(static_cast<std::size_t>(width) * height, 128));
  return m;
}

TEST(VisionService, AnswersAWrongSizedFrameAsNothingSeenAndGoesOn) {
  test::ServiceProcess vision("visform-vision", 2, "tests/integration/world/three.yaml",
                              kWrongSizedDomain);
  ASSERT_TRUE(vision.started());
  dds::Participant world(playedWorldOptions(kWrongSizedDomain));
  auto image = world.makeWriter<sensor_msgs::msg::dds_::Image_PubSubType>(dds::topics::image(2),
                                                                          dds::qos::image(true));
  auto pan = world.makeWriter<visform::msg::PanPubSubType>(dds::topics::pan(2), dds::qos::pan());
  auto obs = world.makeReader<visform::msg::ObservationsPubSubType>(dds::topics::observations(2),
                                                                    dds::qos::observations());
  auto pan_cmd =
      world.makeReader<visform::msg::PanPubSubType>(dds::topics::panCommand(2), dds::qos::pan());
  ASSERT_TRUE(image.waitForReaders(1, milliseconds(10000)));
  ASSERT_TRUE(pan.waitForReaders(1, milliseconds(10000)));
  ASSERT_TRUE(obs.waitForWriters(1, milliseconds(10000)));
  ASSERT_TRUE(pan_cmd.waitForWriters(1, milliseconds(10000)));

  // window_w x window_h at (10, 20) on the tick's pan state (0: whole);
  // the frame is w x h.
  auto frame = [&](std::int64_t stamp_ns, std::size_t bytes, std::uint32_t w = 640,
                   std::uint32_t h = 480, std::uint32_t window_w = 0, std::uint32_t window_h = 0) {
    visform::msg::Pan p;
    p.stamp(dds::toTime(stamp_ns));
    p.angle(0.0);
    p.command(0.0);
    if (window_w > 0) {
      p.window().x_offset(10);
      p.window().y_offset(20);
      p.window().width(window_w);
      p.window().height(window_h);
    }
    EXPECT_TRUE(pan.write(p));
    sensor_msgs::msg::dds_::Image_ m;
    m.header().stamp(dds::toTime(stamp_ns));
    m.width(w);
    m.height(h);
    m.step(w);
    m.encoding("mono8");
    m.data(std::vector<std::uint8_t>(bytes, 128));
    EXPECT_TRUE(image.write(m));
    return obs.waitForSample(milliseconds(5000));
  };
  // Header says 640x480, no bytes came (read as an image: a null pointer).
  const auto bad = frame(0, 0);
  ASSERT_TRUE(bad.has_value()) << "no answer to a wrong-sized frame";
  EXPECT_EQ(dds::toNanoseconds(bad->stamp()), 0);
  EXPECT_TRUE(bad->robots().empty());
  const auto bad_pan = pan_cmd.waitForSample(milliseconds(5000));
  ASSERT_TRUE(bad_pan.has_value());
  EXPECT_EQ(dds::toNanoseconds(bad_pan->stamp()), 0);

  const auto good = frame(30'000'000, 640 * 480);
  ASSERT_TRUE(good.has_value()) << "the service stopped answering";
  EXPECT_EQ(dds::toNanoseconds(good->stamp()), 30'000'000);
  ASSERT_TRUE(pan_cmd.waitForSample(milliseconds(5000)).has_value());
  // A whole-sized frame whose tick's pan state says it is a 200x100 window:
  // it cannot be placed, so nothing is seen (read as that window, VisionCore
  // would throw and the service end); and a true 200x100 window after it.
  const auto misplaced = frame(60'000'000, 640 * 480, 640, 480, 200, 100);
  ASSERT_TRUE(misplaced.has_value()) << "no answer to a frame that is not its window";
  EXPECT_EQ(dds::toNanoseconds(misplaced->stamp()), 60'000'000);
  EXPECT_TRUE(misplaced->robots().empty());
  ASSERT_TRUE(pan_cmd.waitForSample(milliseconds(5000)).has_value());
  const auto windowed = frame(90'000'000, 200 * 100, 200, 100, 200, 100);
  ASSERT_TRUE(windowed.has_value()) << "the service stopped answering";
  EXPECT_EQ(dds::toNanoseconds(windowed->stamp()), 90'000'000);
  EXPECT_EQ(vision.stop(), 0);
}

// Realtime: a readout window whose pan state (it says where the window lies)
// comes after the frame waits for it, instead of being rejected as a frame
// that cannot be placed; the answer carries that state's pan angle.
TEST(VisionService, ARealtimeWindowWaitsForItsPanState) {
  test::ServiceProcess vision(
      "visform-vision",
      {"--robot", "2", std::string(VISFORM_SOURCE_DIR) + "/tests/integration/world/three.yaml",
       "--mode", "realtime"},
      kRealtimeWindowDomain);
  ASSERT_TRUE(vision.started());
  dds::Participant world(playedWorldOptions(kRealtimeWindowDomain));
  auto image = world.makeWriter<sensor_msgs::msg::dds_::Image_PubSubType>(dds::topics::image(2),
                                                                          dds::qos::image(false));
  auto pan = world.makeWriter<visform::msg::PanPubSubType>(dds::topics::pan(2), dds::qos::pan());
  auto pan_cmd =
      world.makeReader<visform::msg::PanPubSubType>(dds::topics::panCommand(2), dds::qos::pan());
  ASSERT_TRUE(image.waitForReaders(1, milliseconds(10000)));
  ASSERT_TRUE(pan.waitForReaders(1, milliseconds(10000)));
  ASSERT_TRUE(pan_cmd.waitForWriters(1, milliseconds(10000)));
  // A sample written before the service's reader matched our writer is
  // lost (images, best effort) or comes with the next heartbeat (pan,
  // seconds later): whole frames and their states until an answer shows
  // both paths (its angle is the states' 0.3).
  const auto ready = dds::test::untilAnswered(
      [&] {
        visform::msg::Pan s;
        s.stamp(dds::toTime(0));
        s.angle(0.3);
        EXPECT_TRUE(pan.write(s));
        EXPECT_TRUE(image.write(grayFrame(640, 480)));
      },
      [&](milliseconds wait) -> std::optional<visform::msg::Pan> {
        auto a = pan_cmd.waitForSample(wait);
        if (a && a->angle() == 0.3) return a;
        return std::nullopt;
      },
      milliseconds(10000), milliseconds(100));
  ASSERT_TRUE(ready.has_value()) << "the service never answered with the pan state";
  std::this_thread::sleep_for(milliseconds(200));
  pan_cmd.takeAll();  // answers to the other warm-up frames
  sensor_msgs::msg::dds_::Image_ m = grayFrame(200, 100);
  m.header().stamp(dds::toTime(30'000'000));
  ASSERT_TRUE(image.write(m));
  std::this_thread::sleep_for(milliseconds(100));  // the frame is there first
  visform::msg::Pan p;
  p.stamp(dds::toTime(30'000'000));
  p.angle(0.7);
  p.command(0.7);
  p.window().x_offset(10);
  p.window().y_offset(20);
  p.window().width(200);
  p.window().height(100);
  ASSERT_TRUE(pan.write(p));
  const auto answer = pan_cmd.waitForSample(milliseconds(5000));
  ASSERT_TRUE(answer.has_value()) << "no answer";
  EXPECT_EQ(dds::toNanoseconds(answer->stamp()), 30'000'000);
  EXPECT_DOUBLE_EQ(answer->angle(), 0.7) << "answered without its pan state";
  EXPECT_EQ(vision.stop(), 0);
}

// A camera that sends no pan state at all (a fixed one, of another
// resolution than the scenario's 640x480) sends no readout windows either:
// its 320x240 frames are whole frames, read with its CameraInfo's K, and its
// leader is seen in them.
TEST(VisionService, AFixedCameraOfAnotherResolutionIsReadWhole) {
  test::ServiceProcess vision("visform-vision", 2, "tests/integration/world/three.yaml",
                              kFixedCameraDomain);
  ASSERT_TRUE(vision.started());
  dds::Participant world(playedWorldOptions(kFixedCameraDomain));
  auto image = world.makeWriter<sensor_msgs::msg::dds_::Image_PubSubType>(dds::topics::image(2),
                                                                          dds::qos::image(true));
  auto info = world.makeWriter<sensor_msgs::msg::dds_::CameraInfo_PubSubType>(
      dds::topics::cameraInfo(2), dds::qos::cameraInfo());
  auto obs = world.makeReader<visform::msg::ObservationsPubSubType>(dds::topics::observations(2),
                                                                    dds::qos::observations());
  ASSERT_TRUE(image.waitForReaders(1, milliseconds(10000)));
  ASSERT_TRUE(info.waitForReaders(1, milliseconds(10000)));
  ASSERT_TRUE(obs.waitForWriters(1, milliseconds(10000)));
  const double f = 160.0 / std::tan(30.0 * M_PI / 180.0);  // 60 deg over 320 px
  Eigen::Matrix3d K;
  K << f, 0, 159.5, 0, f, 119.5, 0, 0, 1;
  sensor_msgs::msg::dds_::CameraInfo_ ci;
  ci.width(320);
  ci.height(240);
  ci.k({K(0, 0), 0, K(0, 2), 0, K(1, 1), K(1, 2), 0, 0, 1});
  ASSERT_TRUE(info.write(ci));
  core::Rng rng(3);
  cv::Mat img = vision::testing::background(rng, cv::Size(320, 240));
  vision::RigidPose pose;
  pose.t = Eigen::Vector3d(0.0, 0.0, 1.0);
  vision::testing::drawFace(img, K, pose, 1, 4);
  sensor_msgs::msg::dds_::Image_ m;
  m.width(320);
  m.height(240);
  m.step(320);
  m.encoding("mono8");
  m.data(std::vector<std::uint8_t>(img.data, img.data + img.total()));
  // The CameraInfo may reach the service after the first frames (a reliable
  // sample written before its reader matched comes with a later heartbeat):
  // frames until one is read with it. Each waits pan_timeout for a pan state.
  // Its face 1 m ahead: its axle 1.27 m (the octagon's apothem 0.22 m and
  // its centre 0.05 m behind the axle), if K is the CameraInfo's.
  double ell = 0.0;
  int answers = 0;
  for (int k = 1; k <= 20 && std::abs(ell - 1.27) > 0.05; ++k) {
    m.header().stamp(dds::toTime(k * 30'000'000LL));
    ASSERT_TRUE(image.write(m));
    const auto answer = obs.waitForSample(milliseconds(3000));
    if (!answer) continue;
    ++answers;
    for (const auto& r : answer->robots())
      if (r.robot_id() == 1U) ell = r.ell();
  }
  EXPECT_GT(answers, 0) << "no answer";
  EXPECT_NEAR(ell, 1.27, 0.05) << "its leader was not seen, or not with the CameraInfo's K";
  EXPECT_EQ(vision.stop(), 0);
}

}  // namespace
}  // namespace visform
