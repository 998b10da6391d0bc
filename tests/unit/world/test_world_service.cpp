// The visform-world process against robots played by this test (oracle
// measurements: the world needs controllers only). A follower's first
// answer may come late: its controller first waits for its vision
// service's writer, which the world's start-up check cannot see, so the
// first lockstep tick allows command_timeout + dds::qos::kFirstAnswerWait (10 s, world_app.cpp).
#include <geometry_msgs/msg/TwistStampedPubSubTypes.h>
#include <gtest/gtest.h>
#include <unistd.h>
#include <visform/msg/ObservationsPubSubTypes.h>
#include <visform/msg/OdometryPubSubTypes.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "service_process.hpp"
#include "visform/dds/participant.hpp"
#include "visform/dds/time.hpp"
#include "visform/dds/topics.hpp"

namespace visform {
namespace {

using std::chrono::milliseconds;
namespace fs = std::filesystem;

// 230-232: above every other test's domains (Fast DDS refuses more than ~232).
int testDomain() { return 230 + static_cast<int>(::getpid() % 3); }

std::string readFile(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct PlayedRobot {
  dds::Reader<visform::msg::OdometryPubSubType> odom;
  dds::Writer<geometry_msgs::msg::dds_::TwistStamped_PubSubType> cmd;
  dds::Reader<visform::msg::ObservationsPubSubType> observations;
};

TEST(WorldService, FirstTickWaitsLongerThanTheCommandTimeout) {
  char tmpl[] = "/tmp/visform-world-service-XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  const fs::path out = tmpl;
  const int domain = testDomain();
  test::ServiceProcess world(
      "visform-world",
      {std::string(VISFORM_SOURCE_DIR) + "/tests/integration/world/three.yaml", "--out",
       out.string(), "--measure", "oracle", "--command-timeout", "0.5", "--startup-timeout", "20"},
      domain);
  ASSERT_TRUE(world.started());

  dds::ParticipantOptions o = dds::namedOptions(
      "robots", {dds::topics::robotPartition(1), dds::topics::robotPartition(2),
                 dds::topics::robotPartition(3)});
  o.domain = domain;
  o.profileFile.clear();
  dds::Participant p(o);
  std::map<int, PlayedRobot> robots;
  for (int k = 1; k <= 3; ++k) {
    const std::vector<std::string> part{dds::topics::robotPartition(k)};
    robots.emplace(k, PlayedRobot{
        p.makeReader<visform::msg::OdometryPubSubType>(dds::topics::odom(k), dds::qos::odom(), part),
        p.makeWriter<geometry_msgs::msg::dds_::TwistStamped_PubSubType>(dds::topics::cmdVel(k),
                                                                         dds::qos::cmdVel(), part),
        p.makeReader<visform::msg::ObservationsPubSubType>(dds::topics::observations(k),
                                                           dds::qos::observations(), part)});
  }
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
      while (auto m = r.odom.take()) held[k] = dds::toNanoseconds(m->stamp());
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

}  // namespace
}  // namespace visform
