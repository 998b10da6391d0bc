// deploy/profiles/ros2.xml lets a stock ROS 2 node see one robot's topics: a
// participant configured as rmw_fastrtps configures one (visform-ros2-listener,
// default QoS from the profile file, type names only) matches robot 2's
// nav_msgs/Odometry writer in partition robot2 and receives its samples, and
// receives nothing of robot 3 (partition robot3); in the default partition
// (the same transport, no partition) it receives nothing at all.
#include <gtest/gtest.h>
#include <nav_msgs/msg/OdometryPubSubTypes.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

#include "visform/dds/dds.hpp"

namespace visform::dds {
namespace {

// 163-164: free of the other DDS tests; one per test, ctest runs them at once.
constexpr int kDomainWithProfile = 163;
constexpr int kDomainWithoutPartition = 164;

const std::string kProfile = std::string(VISFORM_SOURCE_DIR) + "/deploy/profiles/ros2.xml";

// ros2.xml without its publisher and subscriber profiles: the same loopback
// transport, the default (empty) partition of a stock ROS 2 node.
std::string profileWithoutPartition() {
  std::ifstream in(kProfile);
  std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto from = xml.find("    <publisher ");
  const auto to = xml.find("</subscriber>");
  if (from == std::string::npos || to == std::string::npos) return {};
  xml.erase(from, to + std::string("</subscriber>").size() - from);
  const std::string path =
      (std::filesystem::temp_directory_path() / ("visform-ros2-" + std::to_string(::getpid()) + ".xml"))
          .string();
  std::ofstream(path) << xml;
  return path;
}

// Runs the listener for `seconds` with the profile file; its one output line.
std::string listen(int domain, const std::string& topic, double seconds, const std::string& profile) {
  std::string cmd = "FASTRTPS_DEFAULT_PROFILES_FILE=" + profile + " ";
  cmd += std::string(VISFORM_BINARY_DIR) + "/tests/visform-ros2-listener " +
         std::to_string(domain) + " " + topic + " " + std::to_string(seconds) + " 2>&1";
  std::string out;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return out;
  std::array<char, 256> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe) != nullptr) out += buf.data();
  const int status = ::pclose(pipe);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) out += " [exit " + std::to_string(status) + "]";
  return out;
}

// Robots 2 and 3's odometry, as the world publishes it, until stopped.
struct WorldOdometry {
  explicit WorldOdometry(int domain) : participant(options(domain)) {
    for (int k : {2, 3})
      writers.push_back(participant.makeWriter<nav_msgs::msg::dds_::Odometry_PubSubType>(
          topics::odom(k), qos::odom(), {topics::robotPartition(k)}));
    thread = std::thread([this] {
      for (std::int64_t n = 0; !stop; ++n) {
        writers[0].write(makeOdometry(2, {n * 10'000'000, 0.25, 0.0}, {}));
        writers[1].write(makeOdometry(3, {n * 10'000'000, 0.75, 0.0}, {}));
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    });
  }
  ~WorldOdometry() {
    stop = true;
    thread.join();
  }
  static ParticipantOptions options(int domain) {
    ParticipantOptions o = namedOptions("world", {});
    o.domain = domain;
    o.profile_file.clear();
    return o;
  }
  Participant participant;
  std::vector<Writer<nav_msgs::msg::dds_::Odometry_PubSubType>> writers;
  std::atomic<bool> stop{false};
  std::thread thread;
};

int receivedCount(const std::string& line) {
  int n = -1;
  std::sscanf(line.c_str(), "received %d", &n);
  return n;
}

TEST(Ros2Profile, AStockRos2ParticipantSeesItsRobotsOdometryOnly) {
  WorldOdometry world(kDomainWithProfile);
  const std::string robot2 = listen(kDomainWithProfile, topics::odom(2), 4.0, kProfile);
  EXPECT_GT(receivedCount(robot2), 50) << robot2;
  EXPECT_NE(robot2.find("v 0.25"), std::string::npos) << robot2;  // robot 2's, not robot 3's
  const std::string robot3 = listen(kDomainWithProfile, topics::odom(3), 3.0, kProfile);
  EXPECT_EQ(receivedCount(robot3), 0) << robot3;  // partition robot3: not this profile's
}

TEST(Ros2Profile, WithoutItsPartitionsAStockNodeSeesNothing) {
  const std::string profile = profileWithoutPartition();
  ASSERT_FALSE(profile.empty()) << kProfile << " has no publisher/subscriber profiles";
  WorldOdometry world(kDomainWithoutPartition);
  const std::string line = listen(kDomainWithoutPartition, topics::odom(2), 3.0, profile);
  std::filesystem::remove(profile);
  EXPECT_EQ(receivedCount(line), 0) << line;
}

}  // namespace
}  // namespace visform::dds
