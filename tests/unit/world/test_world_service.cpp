// The visform-world process against robots played by this test (oracle
// measurements: the world needs controllers only). A follower's first
// answer may come late: its controller first waits for its vision
// service's writer, which the world's start-up check cannot see, so the
// first lockstep tick allows command_timeout + dds::qos::kFirstAnswerWait (10 s, world_app.cpp).
#include <geometry_msgs/msg/TwistStampedPubSubTypes.h>
#include <gtest/gtest.h>
#include <nav_msgs/msg/OdometryPubSubTypes.h>
#include <sensor_msgs/msg/ImagePubSubTypes.h>
#include <unistd.h>
#include <visform/msg/ObservationsPubSubTypes.h>
#include <visform/msg/PanPubSubTypes.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <set>
#include <map>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "service_process.hpp"
#include "visform/dds/odometry.hpp"
#include "visform/dds/participant.hpp"
#include "visform/dds/time.hpp"
#include "visform/dds/topics.hpp"

namespace visform {
namespace {

using std::chrono::milliseconds;
namespace fs = std::filesystem;

// 230-232: above every other test's domains (Fast DDS refuses more than ~232).
// One fixed domain per test: ctest runs them at once, and on a shared domain
// one test's played robots answer the other's world (their partitions and
// topics are the same).
constexpr int kFirstTickDomain = 230;
constexpr int kWindowDomain = 231;
constexpr int kKeysDomain = 232;

std::string readFile(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct PlayedRobot {
  dds::Reader<nav_msgs::msg::dds_::Odometry_PubSubType> odom;
  dds::Writer<geometry_msgs::msg::dds_::TwistStamped_PubSubType> cmd;
  dds::Reader<visform::msg::ObservationsPubSubType> observations;
};

// The participant that plays three.yaml's robots 1-3, on `domain`.
dds::ParticipantOptions playedRobotsOptions(int domain) {
  dds::ParticipantOptions o =
      dds::namedOptions("robots", {dds::topics::robotPartition(1), dds::topics::robotPartition(2),
                                   dds::topics::robotPartition(3)});
  o.domain = domain;
  o.profile_file.clear();
  return o;
}

// Robots 1-3's odometry, cmd_vel and observations endpoints on `p`.
std::map<int, PlayedRobot> playRobots(dds::Participant& p) {
  std::map<int, PlayedRobot> robots;
  for (int k = 1; k <= 3; ++k) {
    const std::vector<std::string> part{dds::topics::robotPartition(k)};
    robots.emplace(
        k, PlayedRobot{p.makeReader<nav_msgs::msg::dds_::Odometry_PubSubType>(dds::topics::odom(k),
                                                                      dds::qos::odom(), part),
                       p.makeWriter<geometry_msgs::msg::dds_::TwistStamped_PubSubType>(
                           dds::topics::cmdVel(k), dds::qos::cmdVel(), part),
                       p.makeReader<visform::msg::ObservationsPubSubType>(
                           dds::topics::observations(k), dds::qos::observations(), part)});
  }
  return robots;
}

TEST(WorldService, FirstTickWaitsLongerThanTheCommandTimeout) {
  char tmpl[] = "/tmp/visform-world-service-XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  const fs::path out = tmpl;
  const int domain = kFirstTickDomain;
  test::ServiceProcess world(
      "visform-world",
      {std::string(VISFORM_SOURCE_DIR) + "/tests/integration/world/three.yaml", "--out",
       out.string(), "--measure", "oracle", "--command-timeout", "0.5", "--startup-timeout", "20"},
      domain);
  ASSERT_TRUE(world.started());

  dds::Participant p(playedRobotsOptions(domain));
  std::map<int, PlayedRobot> robots = playRobots(p);
  // Robot 2 answers its first tick 1.5 s late: three command timeouts, well
  // inside the first tick's dds::qos::kFirstAnswerWait more.
  const auto late = milliseconds(1500);
  std::optional<std::chrono::steady_clock::time_point> first_seen;
  int exit_code = -1;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::map<int, std::int64_t> held;  // robot -> stamp not answered yet
  while (exit_code < 0 && std::chrono::steady_clock::now() < deadline) {
    for (auto& [k, r] : robots) {
      r.observations.takeAll();
      while (auto m = r.odom.take()) held[k] = dds::readOdometry(*m).stamp_ns;
      auto it = held.find(k);
      if (it == held.end()) continue;
      if (k == 2 && it->second == 0) {
        if (!first_seen) first_seen = std::chrono::steady_clock::now();
        if (std::chrono::steady_clock::now() < *first_seen + late) continue;
      }
      geometry_msgs::msg::dds_::TwistStamped_ c;
      c.header().stamp(dds::toTime(it->second));
      r.cmd.write(c);
      held.erase(it);
    }
    std::this_thread::sleep_for(milliseconds(1));
    exit_code = world.wait(milliseconds(0));
  }
  ASSERT_EQ(exit_code, 0) << readFile(out / "world.log");
  ASSERT_TRUE(first_seen.has_value()) << "robot2's first tick never came";
  const std::string log = readFile(out / "world.log");
  EXPECT_EQ(log.find("dead robot"), std::string::npos) << log;
  // The stall is in the log, and only robot 2's (the others answered at once).
  EXPECT_NE(log.find("world: robot2 answered t=0.000 s after 1."), std::string::npos) << log;
  EXPECT_EQ(log.find("world: robot1 answered"), std::string::npos) << log;
  EXPECT_EQ(log.find("world: robot3 answered"), std::string::npos) << log;
  const std::string status = readFile(out / "status.json");
  EXPECT_NE(status.find("\"dead\":[]"), std::string::npos) << status;
  fs::remove_all(out);
}

// With vision in the loop the world draws each frame in the readout window
// its vision service asked for (pan_cmd.window, answering the frame before):
// the frame is the window's size, its tick's pan state says where it lies,
// and its pixels are the whole frame's there. Robots 2 and 3 are played
// here, standing still (zero commands, pan held), so consecutive frames show
// the same scene. Robot 2 asks for a window after even frames and for the
// whole image after odd ones; robot 3 always for the whole image.
TEST(WorldService, DrawsTheReadoutWindowItsVisionAsksFor) {
  char tmpl[] = "/tmp/visform-world-window-XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  const fs::path out = tmpl;
  const int domain = kWindowDomain;
  // three.yaml's robots with no initial speed: at rest from the start.
  std::string yaml = readFile(fs::path(VISFORM_SOURCE_DIR) / "tests/integration/world/three.yaml");
  for (std::size_t at; (at = yaml.find("speed: 0.3, ")) != std::string::npos;) yaml.erase(at, 12);
  const fs::path scenario = out / "still.yaml";
  std::ofstream(scenario) << yaml;
  test::ServiceProcess world("visform-world",
                             {scenario.string(), "--out", (out / "run").string(), "--measure",
                              "vision", "--startup-timeout", "20"},
                             domain);
  ASSERT_TRUE(world.started());

  dds::Participant p(playedRobotsOptions(domain));
  struct Camera {
    dds::Reader<sensor_msgs::msg::dds_::Image_PubSubType> image;
    dds::Reader<visform::msg::PanPubSubType> pan;
    dds::Writer<visform::msg::PanPubSubType> pan_cmd;
    std::map<std::int64_t, visform::msg::Pan> states;               // by stamp
    std::map<std::int64_t, sensor_msgs::msg::dds_::Image_> frames;  // not answered yet
    int answered = 0;
  };
  std::map<int, PlayedRobot> robots = playRobots(p);
  std::map<int, Camera> cameras;
  for (int k = 2; k <= 3; ++k) {  // the formation leader has no camera
    const std::vector<std::string> part{dds::topics::robotPartition(k)};
    cameras.emplace(k, Camera{p.makeReader<sensor_msgs::msg::dds_::Image_PubSubType>(
                                  dds::topics::image(k), dds::qos::image(true), part),
                              p.makeReader<visform::msg::PanPubSubType>(dds::topics::pan(k),
                                                                        dds::qos::pan(), part),
                              p.makeWriter<visform::msg::PanPubSubType>(dds::topics::panCommand(k),
                                                                        dds::qos::pan(), part),
                              {},
                              {}});
  }
  const cv::Rect asked(150, 200, 240, 120);
  std::optional<cv::Mat> last_whole;  // robot 2's
  int windows_seen = 0, wholes_seen = 0, compared = 0;
  double worst_diff = 0.0;
  int exit_code = -1;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::map<int, std::int64_t> held;
  while (exit_code < 0 && std::chrono::steady_clock::now() < deadline) {
    for (auto& [k, r] : robots) {
      r.observations.takeAll();
      while (auto m = r.odom.take()) held[k] = dds::readOdometry(*m).stamp_ns;
      if (auto it = held.find(k); it != held.end()) {
        geometry_msgs::msg::dds_::TwistStamped_ c;  // stand still
        c.header().stamp(dds::toTime(it->second));
        r.cmd.write(c);
        held.erase(it);
      }
    }
    for (auto& [k, c] : cameras) {
      for (const auto& m : c.pan.takeAll()) c.states[dds::toNanoseconds(m.stamp())] = m;
      while (auto f = c.image.take()) c.frames[dds::toNanoseconds(f->header().stamp())] = *f;
      for (auto it = c.frames.begin(); it != c.frames.end();) {
        const auto st = c.states.find(it->first);
        if (st == c.states.end()) break;  // its pan state comes later
        const auto& f = it->second;
        const auto& w = st->second.window();
        const cv::Mat img(static_cast<int>(f.height()), static_cast<int>(f.width()), CV_8UC1,
                          const_cast<std::uint8_t*>(f.data().data()), f.step());
        const bool expect_window = k == 2 && c.answered % 2 == 1;  // answer n-1 was even
        if (expect_window) {
          EXPECT_EQ(w.x_offset(), static_cast<std::uint32_t>(asked.x));
          EXPECT_EQ(w.y_offset(), static_cast<std::uint32_t>(asked.y));
          EXPECT_EQ(w.width(), static_cast<std::uint32_t>(asked.width));
          EXPECT_EQ(w.height(), static_cast<std::uint32_t>(asked.height));
          EXPECT_EQ(f.width(), static_cast<std::uint32_t>(asked.width));
          EXPECT_EQ(f.height(), static_cast<std::uint32_t>(asked.height));
          if (last_whole && img.size() == asked.size()) {
            worst_diff = std::max(worst_diff, cv::norm(img, (*last_whole)(asked), cv::NORM_INF));
            ++compared;
          }
          ++windows_seen;
        } else {
          EXPECT_EQ(w.width(), 0U);
          EXPECT_EQ(w.height(), 0U);
          EXPECT_EQ(f.width(), 640U);
          EXPECT_EQ(f.height(), 480U);
          if (k == 2) last_whole = img.clone();
          ++wholes_seen;
        }
        visform::msg::Pan answer;
        answer.stamp(f.header().stamp());
        answer.angle(st->second.angle());
        answer.command(st->second.angle());  // hold the pan: the scene stays still
        if (k == 2 && c.answered % 2 == 0) {
          answer.window().x_offset(static_cast<std::uint32_t>(asked.x));
          answer.window().y_offset(static_cast<std::uint32_t>(asked.y));
          answer.window().width(static_cast<std::uint32_t>(asked.width));
          answer.window().height(static_cast<std::uint32_t>(asked.height));
        }
        c.pan_cmd.write(answer);
        ++c.answered;
        it = c.frames.erase(it);
      }
    }
    std::this_thread::sleep_for(milliseconds(1));
    exit_code = world.wait(milliseconds(0));
  }
  ASSERT_EQ(exit_code, 0) << readFile(out / "run/world.log");
  const std::string log = readFile(out / "run/world.log");
  EXPECT_EQ(log.find("dead robot"), std::string::npos) << log;
  // 3 s at 30 ms: 100 frames per camera, half of robot 2's in the window.
  EXPECT_GE(windows_seen, 45);
  EXPECT_GE(wholes_seen, 140);
  EXPECT_GE(compared, 40);
  EXPECT_EQ(worst_diff, 0.0) << "a window's pixels are not the whole frame's there";
  const std::string summary = readFile(out / "run/summary.json");
  EXPECT_NE(summary.find("\"frames_windowed\": " + std::to_string(windows_seen)), std::string::npos)
      << summary;
  fs::remove_all(out);
}

std::set<std::string> keysOf(const nlohmann::json& j) {
  std::set<std::string> k;
  for (const auto& [key, value] : j.items()) k.insert(key);
  return k;
}

nlohmann::json readJson(const fs::path& p) { return nlohmann::json::parse(readFile(p)); }

// One schema for every program's run folder (docs/run-folder.md): the world
// (oracle measurements, robots played here) and the ideal simulator write
// run.json, status.json, events.json and summary.json with the same keys.
TEST(RunFolderSchema, VisformSimAndVisformWorldWriteTheSameKeys) {
  char tmpl[] = "/tmp/visform-run-keys-XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  const fs::path out = tmpl;
  const std::string scenario = std::string(VISFORM_SOURCE_DIR) + "/tests/integration/world/three.yaml";
  test::ServiceProcess world("visform-world",
                             {scenario, "--out", (out / "world").string(), "--measure", "oracle",
                              "--startup-timeout", "20"},
                             kKeysDomain);
  ASSERT_TRUE(world.started());
  dds::Participant p(playedRobotsOptions(kKeysDomain));
  std::map<int, PlayedRobot> robots = playRobots(p);
  int exit_code = -1;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (exit_code < 0 && std::chrono::steady_clock::now() < deadline) {
    for (auto& [k, r] : robots) {
      r.observations.takeAll();
      while (auto m = r.odom.take()) {
        geometry_msgs::msg::dds_::TwistStamped_ c;
        c.header().stamp(dds::toTime(dds::readOdometry(*m).stamp_ns));
        r.cmd.write(c);
      }
    }
    std::this_thread::sleep_for(milliseconds(1));
    exit_code = world.wait(milliseconds(0));
  }
  ASSERT_EQ(exit_code, 0) << readFile(out / "world" / "world.log");
  test::ServiceProcess sim("visform-sim", {scenario, "--out", (out / "sim").string(), "--no-plots", "-q"},
                           kKeysDomain);
  ASSERT_EQ(sim.wait(std::chrono::seconds(60)), 0);

  for (const char* file : {"run.json", "status.json", "summary.json"}) {
    const auto w = readJson(out / "world" / file), s = readJson(out / "sim" / file);
    EXPECT_EQ(keysOf(w), keysOf(s)) << file << "\nworld: " << w.dump() << "\nsim: " << s.dump();
  }
  const auto ws = readJson(out / "world" / "summary.json"), ss = readJson(out / "sim" / "summary.json");
  ASSERT_EQ(ws["followers"].size(), 2U);
  ASSERT_EQ(ss["followers"].size(), 2U);
  EXPECT_EQ(keysOf(ws["followers"][0]), keysOf(ss["followers"][0]));
  EXPECT_EQ(ws["tool"], "visform-world");
  EXPECT_EQ(ss["tool"], "visform-sim");
  EXPECT_EQ(ws["measure"], "oracle");
  EXPECT_EQ(ss["measure"], "ideal");
  EXPECT_EQ(ws["mode"], "lockstep");
  EXPECT_EQ(ss["mode"], "ideal");
  EXPECT_EQ(readJson(out / "world" / "status.json")["state"], "done");
  EXPECT_EQ(readJson(out / "sim" / "status.json")["state"], "done");
  // Both events.json files are {"events": [...]}; the sim's are its laws' status changes.
  EXPECT_TRUE(readJson(out / "world" / "events.json")["events"].is_array());
  EXPECT_TRUE(readJson(out / "sim" / "events.json")["events"].is_array());
  fs::remove_all(out);
}

}  // namespace
}  // namespace visform
