// TransportOptions::receive_over_udp: the participant's readers advertise UDPv4
// unicast locators only (so peers cannot stall its reception by dying inside
// a shared-memory port lock), while the participant keeps its shared-memory
// default locator (without one Fast DDS also sends over UDP only); samples
// arrive.
#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <geometry_msgs/msg/TwistStampedPubSubTypes.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "test_domain.hpp"
#include "test_match.hpp"
#include "visform/dds/error.hpp"
#include "visform/dds/participant.hpp"
#include "visform/dds/time.hpp"
#include "visform/dds/topics.hpp"

namespace visform::dds {
namespace {

using std::chrono::milliseconds;
using TwistType = geometry_msgs::msg::dds_::TwistStamped_PubSubType;
namespace rtps = eprosima::fastrtps::rtps;

// Records the user-data unicast locators each discovered participant (by
// name) and reader (by "reader:" + topic) advertises.
class LocatorWatch : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status != rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) return;
    std::lock_guard lock(mutex_);
    seen_.emplace_back(info.info.m_participantName.to_string(),
                       std::vector<rtps::Locator_t>(info.info.default_locators.unicast.begin(),
                                                    info.info.default_locators.unicast.end()));
    cv_.notify_all();
  }
  void on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant*,
                               rtps::ReaderDiscoveryInfo&& info) override {
    if (info.status != rtps::ReaderDiscoveryInfo::DISCOVERED_READER) return;
    const auto& unicast = info.info.remote_locators().unicast;
    std::lock_guard lock(mutex_);
    seen_.emplace_back("reader:" + info.info.topicName().to_string(),
                       std::vector<rtps::Locator_t>(unicast.begin(), unicast.end()));
    cv_.notify_all();
  }
  // Kinds advertised by a participant (its name) or a reader ("reader:" + topic).
  std::vector<std::int32_t> kindsOf(const std::string& name, milliseconds timeout) {
    std::vector<std::int32_t> out;
    for (const auto& l : locatorsOf(name, timeout)) out.push_back(l.kind);
    return out;
  }
  // Unicast ports advertised by the reader on `topic`.
  std::vector<std::uint32_t> portsOf(const std::string& topic, milliseconds timeout) {
    std::vector<std::uint32_t> out;
    for (const auto& l : locatorsOf("reader:" + topic, timeout)) out.push_back(l.port);
    return out;
  }

 private:
  std::vector<rtps::Locator_t> locatorsOf(const std::string& name, milliseconds timeout) {
    std::unique_lock lock(mutex_);
    std::vector<rtps::Locator_t> out;
    cv_.wait_for(lock, timeout, [&] {
      for (const auto& [n, l] : seen_)
        if (n == name) {
          out = l;
          return true;
        }
      return false;
    });
    return out;
  }

  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<std::pair<std::string, std::vector<rtps::Locator_t>>> seen_;
};

ParticipantOptions inTestDomain(ParticipantOptions o) {
  o.domain = test::domain();
  o.profile_file.clear();
  return o;
}

TEST(ReceiveOverUdp, ReadersAdvertiseUdpOnlyAndReceive) {
  LocatorWatch watch;
  Participant observer(inTestDomain(namedOptions("observer", {"robot1"})), &watch);
  ParticipantOptions wo = inTestDomain(namedOptions("udp_receiver", {"robot1"}));
  wo.transport.receive_over_udp = true;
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
  ASSERT_TRUE(test::matchedBothWays(w, r, milliseconds(5000)));
  geometry_msgs::msg::dds_::TwistStamped_ m;
  m.header().stamp(toTime(42'000'000));
  m.twist().linear().x(0.25);
  ASSERT_TRUE(w.write(m));
  auto got = r.waitForSample(milliseconds(2000));
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(toNanoseconds(got->header().stamp()), 42'000'000);
  EXPECT_DOUBLE_EQ(got->twist().linear().x(), 0.25);
}

// receive_thread_per_reader: each reader its own port (so its own Fast DDS
// receive thread); without it all readers share one.
TEST(ReceiveOverUdp, ThreadPerReaderGivesEachReaderItsOwnPort) {
  for (const bool perReader : {false, true}) {
    LocatorWatch watch;
    Participant observer(inTestDomain(namedOptions("observer", {"robot1"})), &watch);
    ParticipantOptions o = inTestDomain(robotOptions(1, "controller"));
    o.transport.receive_over_udp = true;
    o.transport.receive_thread_per_reader = perReader;
    Participant p(o);
    auto a = p.makeReader<TwistType>(topics::cmdVel(1), qos::cmdVel());
    auto b = p.makeReader<TwistType>(topics::odom(1), qos::cmdVel());
    const auto pa = watch.portsOf(topics::cmdVel(1), milliseconds(5000));
    const auto pb = watch.portsOf(topics::odom(1), milliseconds(5000));
    ASSERT_EQ(pa.size(), 1u);
    ASSERT_EQ(pb.size(), 1u);
    if (perReader)
      EXPECT_NE(pa.front(), pb.front());
    else
      EXPECT_EQ(pa.front(), pb.front());
  }
}

// Reader::onData runs on the receive thread, and with a receive thread per
// reader one reader's callback can wait for another reader's sample (the
// controller waits in its odometry callback for the frame's observations).
// With one shared receive thread that wait could only time out.
TEST(ReceiveOverUdp, CallbackWaitsForAnotherReadersSample) {
  // As between processes: without this Fast DDS hands a sample to a reader
  // of the same process on the writing thread (this test's process runs it
  // alone: ctest starts each test in a process of its own).
  eprosima::fastrtps::LibrarySettingsAttributes lib;
  lib.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(lib);
  ParticipantOptions o = inTestDomain(robotOptions(1, "controller"));
  o.transport.receive_over_udp = true;
  o.transport.receive_thread_per_reader = true;
  Participant p(o);
  Participant peer(inTestDomain(namedOptions("world", {"robot1"})));
  auto first = p.makeReader<TwistType>(topics::odom(1), qos::cmdVel());
  auto second = p.makeReader<TwistType>(topics::cmdVel(1), qos::cmdVel());
  auto w1 = peer.makeWriter<TwistType>(topics::odom(1), qos::cmdVel());
  auto w2 = peer.makeWriter<TwistType>(topics::cmdVel(1), qos::cmdVel());
  ASSERT_TRUE(test::matchedBothWays(w1, first, milliseconds(5000)));
  ASSERT_TRUE(test::matchedBothWays(w2, second, milliseconds(5000)));

  std::mutex m;
  std::condition_variable cv;
  std::vector<std::int64_t> got;  // stamps: first's, then the second's it waited for
  bool other_thread = false;
  const auto test_thread = std::this_thread::get_id();
  first.onData([&] {
    while (auto s = first.take()) {
      auto t = second.waitForSample(milliseconds(3000));
      std::lock_guard lock(m);
      other_thread = std::this_thread::get_id() != test_thread;
      got.push_back(toNanoseconds(s->header().stamp()));
      got.push_back(t ? toNanoseconds(t->header().stamp()) : -1);
      cv.notify_all();
    }
  });
  geometry_msgs::msg::dds_::TwistStamped_ s;
  s.header().stamp(toTime(1'000'000));
  ASSERT_TRUE(w1.write(s));
  std::this_thread::sleep_for(milliseconds(100));  // the callback is waiting now
  s.header().stamp(toTime(2'000'000));
  ASSERT_TRUE(w2.write(s));
  {
    std::unique_lock lock(m);
    ASSERT_TRUE(cv.wait_for(lock, milliseconds(5000), [&] { return got.size() >= 2; }));
    EXPECT_TRUE(other_thread);
    EXPECT_EQ(got[0], 1'000'000);
    EXPECT_EQ(got[1], 2'000'000);
  }
  // Switched off: later samples stay in the reader.
  first.onData({});
  s.header().stamp(toTime(3'000'000));
  ASSERT_TRUE(w1.write(s));
  auto later = first.waitForSample(milliseconds(3000));
  ASSERT_TRUE(later.has_value());
  EXPECT_EQ(toNanoseconds(later->header().stamp()), 3'000'000);
  std::lock_guard lock(m);
  EXPECT_EQ(got.size(), 2u);
}

TEST(ReceiveOverUdp, NeedsUdp) {
  ParticipantOptions o = inTestDomain(namedOptions("udp_receiver", {}));
  o.transport.receive_over_udp = true;
  o.transport.udp = false;
  EXPECT_THROW(Participant p(o), DdsError);
}

}  // namespace
}  // namespace visform::dds
