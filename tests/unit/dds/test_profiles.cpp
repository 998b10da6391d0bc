// deploy/profiles/*.xml and the in-code transport are the same configuration.
#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <geometry_msgs/msg/TwistStampedPubSubTypes.h>

#include "visform/dds/error.hpp"
#include "visform/dds/participant.hpp"
#include "test_domain.hpp"
#include "test_match.hpp"
#include "visform/dds/topics.hpp"

namespace visform::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastdds::rtps;
const std::string kProfiles = std::string(VISFORM_SOURCE_DIR) + "/deploy/profiles/";

struct TransportSummary {
  bool builtin = true;
  std::uint32_t shmSegment = 0;
  std::vector<std::string> udp_whitelist;
  int udp_count = 0;
  int shm_count = 0;
  std::uint32_t leaseSec = 0;
};

TransportSummary summarize(const fdds::DomainParticipantQos& q) {
  TransportSummary s;
  s.builtin = q.transport().use_builtin_transports;
  for (const auto& t : q.transport().user_transports) {
    if (auto shm = std::dynamic_pointer_cast<rtps::SharedMemTransportDescriptor>(t)) {
      ++s.shm_count;
      s.shmSegment = shm->segment_size();
    } else if (auto udp = std::dynamic_pointer_cast<rtps::UDPv4TransportDescriptor>(t)) {
      ++s.udp_count;
      s.udp_whitelist = udp->interfaceWhiteList;
    }
  }
  s.leaseSec = static_cast<std::uint32_t>(q.wire_protocol().builtin.discovery_config.leaseDuration.seconds);
  return s;
}

ParticipantOptions opts(int domain, const std::string& profile) {
  ParticipantOptions o = robotOptions(1, "profile_test");
  o.domain = domain;
  o.profile_file = profile;
  return o;
}

TEST(Profiles, LocalhostXmlEqualsInCodeDefault) {
  Participant code(opts(test::domain(), ""));
  Participant xml(opts(test::domain(), kProfiles + "localhost.xml"));
  const auto a = summarize(code.native()->get_qos());
  const auto b = summarize(xml.native()->get_qos());
  EXPECT_FALSE(a.builtin);
  EXPECT_FALSE(b.builtin);
  EXPECT_EQ(a.shm_count, 1);
  EXPECT_EQ(b.shm_count, 1);
  EXPECT_EQ(a.udp_count, 1);
  EXPECT_EQ(b.udp_count, 1);
  EXPECT_EQ(a.shmSegment, b.shmSegment);
  EXPECT_EQ(a.udp_whitelist, std::vector<std::string>{"127.0.0.1"});
  EXPECT_EQ(b.udp_whitelist, a.udp_whitelist);
  EXPECT_EQ(a.leaseSec, 10u);
  EXPECT_EQ(b.leaseSec, 10u);
  EXPECT_EQ(xml.name(), "robot1/profile_test");
}

TEST(Profiles, XmlParticipantTalksToCodeParticipant) {
  using T = geometry_msgs::msg::dds_::TwistStamped_PubSubType;
  Participant code(opts(test::domain(), ""));
  Participant xml(opts(test::domain(), kProfiles + "localhost.xml"));
  auto w = xml.makeWriter<T>(topics::cmdVel(1), qos::observations());
  auto r = code.makeReader<T>(topics::cmdVel(1), qos::observations());
  ASSERT_TRUE(test::matchedBothWays(w, r, std::chrono::milliseconds(5000)));
  geometry_msgs::msg::dds_::TwistStamped_ m;
  m.twist().linear().x(0.42);
  ASSERT_TRUE(w.write(m));
  auto got = r.waitForSample(std::chrono::milliseconds(2000));
  ASSERT_TRUE(got.has_value());
  EXPECT_DOUBLE_EQ(got->twist().linear().x(), 0.42);
}

TEST(Profiles, UdpOnlyTemplateHasNoSharedMemoryNorBuiltins) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  ASSERT_EQ(factory->load_XML_profiles_file(kProfiles + "udp_only.xml"),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  fdds::DomainParticipantQos q;
  ASSERT_EQ(factory->get_participant_qos_from_profile("visform_udp_only", q),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  const auto s = summarize(q);
  EXPECT_FALSE(s.builtin);
  EXPECT_EQ(s.shm_count, 0);
  EXPECT_EQ(s.udp_count, 1);
  EXPECT_EQ(s.udp_whitelist.size(), 2u);
  EXPECT_TRUE(q.wire_protocol().builtin.metatrafficMulticastLocatorList.empty());
  EXPECT_EQ(q.wire_protocol().builtin.initialPeersList.size(), 2u);
}

TEST(Profiles, MissingFileIsAClearError) {
  try {
    Participant p(opts(test::domain(), "/nonexistent/profile.xml"));
    FAIL() << "no error";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/profile.xml"), std::string::npos);
  }
}

}  // namespace
}  // namespace visform::dds
