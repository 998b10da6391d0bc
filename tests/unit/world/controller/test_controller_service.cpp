// The visform-controller process against a world played by this test: one
// cmd_vel per tick of odometry, and the same command again when the world
// repeats a tick (odometry and cmd_vel are best effort: the lockstep world
// sends a tick's odometry again while its command is missing).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <geometry_msgs/msg/TwistStampedPubSubTypes.h>
#include <visform/msg/OdometryPubSubTypes.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>
#include <thread>

#include "visform/dds/participant.hpp"
#include "visform/dds/time.hpp"
#include "visform/dds/topics.hpp"

namespace visform {
namespace {

using std::chrono::milliseconds;
using Twist = geometry_msgs::msg::dds_::TwistStamped_;

// 160-169: free of the integration tests (60-155) and test_dds (170-229).
int testDomain() { return 160 + static_cast<int>(::getpid() % 10); }

// Starts `visform-controller --robot 1 three.yaml` in testDomain(); SIGTERMs
// it (SIGKILL after 5 s) on destruction.
class ControllerProcess {
 public:
  ControllerProcess() {
    const std::string bin = std::string(VISFORM_BINARY_DIR) + "/bin/visform-controller";
    const std::string scenario =
        std::string(VISFORM_SOURCE_DIR) + "/tests/integration/world/three.yaml";
    const std::string domain = std::to_string(testDomain());
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setenv("VISFORM_DOMAIN", domain.c_str(), 1);
      ::execl(bin.c_str(), bin.c_str(), "--robot", "1", scenario.c_str(), nullptr);
      ::_exit(127);
    }
  }
  ~ControllerProcess() {
    if (pid_ > 0 && exit_code_ < 0) stop();
  }
  int stop() {
    ::kill(pid_, SIGTERM);
    int status = 0;
    for (int i = 0; i < 500; ++i) {
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        return exit_code_;
      }
      std::this_thread::sleep_for(milliseconds(10));
    }
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, &status, 0);
    exit_code_ = 137;
    return exit_code_;
  }
  bool started() const { return pid_ > 0; }

 private:
  pid_t pid_ = -1;
  int exit_code_ = -1;
};

TEST(ControllerService, AnswersEachTickAndARepeatedTickWithTheSameCommand) {
  ControllerProcess controller;
  ASSERT_TRUE(controller.started());
  dds::ParticipantOptions o = dds::namedOptions("world", {dds::topics::robotPartition(1)});
  o.domain = testDomain();
  o.profileFile.clear();
  dds::Participant world(o);
  auto odom = world.makeWriter<visform::msg::OdometryPubSubType>(dds::topics::odom(1), dds::qos::odom());
  auto cmd = world.makeReader<geometry_msgs::msg::dds_::TwistStamped_PubSubType>(dds::topics::cmdVel(1),
                                                                                  dds::qos::cmdVel());
  ASSERT_TRUE(odom.waitForReaders(1, milliseconds(10000)));
  ASSERT_TRUE(cmd.waitForWriters(1, milliseconds(10000)));
  std::this_thread::sleep_for(milliseconds(200));  // best effort: let the match settle both ways

  auto tick = [&](std::int64_t stamp_ns) {
    visform::msg::Odometry m;
    m.stamp(dds::toTime(stamp_ns));
    m.v(0.0);
    m.omega(0.0);
    EXPECT_TRUE(odom.write(m));
    return cmd.waitForSample(milliseconds(3000));
  };
  const std::optional<Twist> first = tick(0);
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
  visform::msg::Odometry old;
  old.stamp(dds::toTime(0));
  ASSERT_TRUE(odom.write(old));
  EXPECT_FALSE(cmd.waitForSample(milliseconds(300)).has_value());
  EXPECT_EQ(controller.stop(), 0);
}

}  // namespace
}  // namespace visform
