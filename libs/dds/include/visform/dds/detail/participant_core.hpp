// Internal: owns the Fast DDS participant and its publishers/subscribers per
// partition set; shared by the Participant handle and every endpoint.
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

#include "visform/dds/domain.hpp"
#include "visform/dds/error.hpp"
#include "visform/dds/qos.hpp"

namespace visform::dds::detail {

class ParticipantCore {
 public:
  explicit ParticipantCore(const ParticipantOptions& options,
                           eprosima::fastdds::dds::DomainParticipantListener* listener = nullptr);
  ~ParticipantCore();
  ParticipantCore(const ParticipantCore&) = delete;
  ParticipantCore& operator=(const ParticipantCore&) = delete;

  const std::string& name() const { return name_; }
  int domain() const { return domain_; }
  const std::vector<std::string>& defaultPartitions() const { return partitions_; }
  eprosima::fastdds::dds::DomainParticipant* participant() const { return participant_; }

  // Registers the type (once) and finds or creates the topic.
  eprosima::fastdds::dds::Topic* topic(const std::string& name,
                                       eprosima::fastdds::dds::TopicDataType* newType);
  eprosima::fastdds::dds::Publisher* publisher(const std::vector<std::string>& partitions);
  eprosima::fastdds::dds::Subscriber* subscriber(const std::vector<std::string>& partitions);

  static eprosima::fastdds::dds::DataWriterQos writerQos(const Qos& qos);
  static eprosima::fastdds::dds::DataReaderQos readerQos(const Qos& qos);

 private:
  std::string name_;
  int domain_;
  std::vector<std::string> partitions_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  std::mutex mutex_;
  std::map<std::vector<std::string>, eprosima::fastdds::dds::Publisher*> publishers_;
  std::map<std::vector<std::string>, eprosima::fastdds::dds::Subscriber*> subscribers_;
};

}  // namespace visform::dds::detail
