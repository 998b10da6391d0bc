// Internal (src only): what ParticipantCore holds, with the Fast DDS headers.
#pragma once

#include <fastdds/dds/core/policy/QosPolicies.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "visform/dds/detail/participant_core.hpp"

namespace visform::dds::detail {

struct ParticipantCore::Impl {
  std::string name;
  int domain = 0;
  std::vector<std::string> partitions;
  eprosima::fastdds::dds::DomainParticipant* participant = nullptr;
  std::mutex mutex;
  std::map<std::vector<std::string>, eprosima::fastdds::dds::Publisher*> publishers;
  std::map<std::vector<std::string>, eprosima::fastdds::dds::Subscriber*> subscribers;
  // TransportOptions::receive_over_udp: the readers' UDPv4 unicast locator;
  // empty: the participant's defaults. With receive_thread_per_reader each
  // reader gets a port of its own on reader_udp_address instead.
  eprosima::fastrtps::rtps::LocatorList_t reader_unicast;
  std::string reader_udp_address;

  // Registers the type (once) and finds or creates the topic; owns newType.
  eprosima::fastdds::dds::Topic* topic(const std::string& name, eprosima::fastdds::dds::TopicDataType* newType);
  eprosima::fastdds::dds::Publisher* publisher(const std::vector<std::string>& partitions);
  eprosima::fastdds::dds::Subscriber* subscriber(const std::vector<std::string>& partitions);
};

// A UDPv4 locator on `ip` with a port free right now (probed by binding port 0).
eprosima::fastrtps::rtps::Locator_t freeUdpLocator(const std::string& ip);
eprosima::fastdds::dds::DataWriterQos writerQos(const Qos& qos);
eprosima::fastdds::dds::DataReaderQos readerQos(const Qos& qos);
eprosima::fastrtps::Duration_t toDuration(std::chrono::nanoseconds d);

}  // namespace visform::dds::detail
