// TransportOptions::receiveOverUdp: the participant's readers advertise UDPv4
// unicast locators only (so peers cannot stall its reception by dying inside
// a shared-memory port lock), while the participant keeps its shared-memory
// default locator (without one Fast DDS also sends over UDP only); samples
// arrive.
#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <geometry_msgs/msg/TwistStampedPubSubTypes.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <vector>

#include "test_domain.hpp"
#include "visform/dds/error.hpp"
#include "visform/dds/participant.hpp"
#include "visform/dds/time.hpp"
#include "visform/dds/topics.hpp"

namespace visform::dds {
namespace {

using std::chrono::milliseconds;
using TwistType = geometry_msgs::msg::dds_::TwistStamped_PubSubType;
namespace rtps = eprosima::fastrtps::rtps;

// Records the user-data unicast locator kinds each discovered participant
// advertises, by participant name.
class LocatorWatch : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status != rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) return;
    std::vector<std::int32_t> kinds;
    for (const auto& l : info.info.default_locators.unicast) kinds.push_back(l.kind);
    std::lock_guard lock(mutex_);
    seen_.emplace_back(info.info.m_participantName.to_string(), kinds);
    cv_.notify_all();
  }
  void on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant*,
                               rtps::ReaderDiscoveryInfo&& info) override {
    if (info.status != rtps::ReaderDiscoveryInfo::DISCOVERED_READER) return;
    std::vector<std::int32_t> kinds;
    for (const auto& l : info.info.remote_locators().unicast) kinds.push_back(l.kind);
    std::lock_guard lock(mutex_);
    seen_.emplace_back("reader:" + info.info.topicName().to_string(), kinds);
    cv_.notify_all();
  }
  // Kinds advertised by a participant (its name) or a reader ("reader:" + topic).
  std::vector<std::int32_t> kindsOf(const std::string& name, milliseconds timeout) {
    std::unique_lock lock(mutex_);
    std::vector<std::int32_t> out;
    cv_.wait_for(lock, timeout, [&] {
      for (const auto& [n, k] : seen_)
        if (n == name) {
          out = k;
          return true;
        }
      return false;
    });
    return out;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<std::pair<std::string, std::vector<std::int32_t>>> seen_;
};

ParticipantOptions inTestDomain(ParticipantOptions o) {
  o.domain = test::domain();
  o.profileFile.clear();
  return o;
}

TEST(ReceiveOverUdp, ReadersAdvertiseUdpOnlyAndReceive) {
  LocatorWatch watch;
  Participant observer(inTestDomain(namedOptions("observer", {"robot1"})), &watch);
  ParticipantOptions wo = inTestDomain(namedOptions("udp_receiver", {"robot1"}));
  wo.transport.receiveOverUdp = true;
  Participant world(wo);
  Participant robot(inTestDomain(robotOptions(1, "controller")));

  // The participant keeps shared memory (its writers send over it), like a
  // default participant.
  for (const char* name : {"udp_receiver", "robot1/controller"}) {
    const auto kinds = watch.kindsOf(name, milliseconds(5000));
    EXPECT_NE(std::find(kinds.begin(), kinds.end(), LOCATOR_KIND_SHM), kinds.end()) << name;
  }
  auto r = world.makeReader<TwistType>(topics::cmdVel(1), qos::cmdVel());
  const auto reader_kinds = watch.kindsOf("reader:" + topics::cmdVel(1), milliseconds(5000));
  ASSERT_FALSE(reader_kinds.empty());
  for (auto k : reader_kinds) EXPECT_EQ(k, LOCATOR_KIND_UDPv4);

  auto w = robot.makeWriter<TwistType>(topics::cmdVel(1), qos::cmdVel());
  ASSERT_TRUE(w.waitForReaders(1, milliseconds(5000)));
  geometry_msgs::msg::dds_::TwistStamped_ m;
  m.header().stamp(toTime(42'000'000));
  m.twist().linear().x(0.25);
  ASSERT_TRUE(w.write(m));
  auto got = r.waitForSample(milliseconds(2000));
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(toNanoseconds(got->header().stamp()), 42'000'000);
  EXPECT_DOUBLE_EQ(got->twist().linear().x(), 0.25);
}

TEST(ReceiveOverUdp, NeedsUdp) {
  ParticipantOptions o = inTestDomain(namedOptions("udp_receiver", {}));
  o.transport.receiveOverUdp = true;
  o.transport.udp = false;
  EXPECT_THROW(Participant p(o), DdsError);
}

}  // namespace
}  // namespace visform::dds
