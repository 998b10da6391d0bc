// One DDS participant, scoped by name and partition (docs/architecture.md §1: a robot's
// services use only their own robot's topics). Creates typed writers and
// readers:
//
//   dds::ShutdownSignal shutdown;                       // first thing in main
//   auto p = dds::Participant::forRobot(1, "vision");   // robot1/vision, partition robot1
//   auto obs = p.makeWriter<visform::msg::ObservationsPubSubType>(
//       dds::topics::observations(1), dds::qos::observations());
//   auto img = p.makeReader<sensor_msgs::msg::dds_::Image_PubSubType>(
//       dds::topics::image(1), dds::qos::image(true));
//   while (!shutdown.requested())
//     if (auto frame = img.waitForSample(std::chrono::milliseconds(100))) ...
//
// Writers and readers keep the participant's DDS entities alive, so they may
// outlive the Participant handle. Throws dds::DdsError when DDS refuses.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "visform/dds/detail/participant_core.hpp"
#include "visform/dds/domain.hpp"
#include "visform/dds/qos.hpp"
#include "visform/dds/reader.hpp"
#include "visform/dds/writer.hpp"

namespace visform::dds {

class Participant {
 public:
  explicit Participant(const ParticipantOptions& options);
  // With a listener for discovery and status callbacks (the audit); the
  // listener must outlive the participant's DDS entities.
  Participant(const ParticipantOptions& options, eprosima::fastdds::dds::DomainParticipantListener* listener);
  // "robot<k>/<service>" in partition "robot<k>", domain from VISFORM_DOMAIN.
  static Participant forRobot(int robot, const std::string& service);
  // Any other participant (world, audit, tools) with default partitions.
  static Participant named(const std::string& name, std::vector<std::string> partitions);

  const std::string& name() const { return core_->name(); }
  int domain() const { return core_->domain(); }
  const std::vector<std::string>& partitions() const { return core_->defaultPartitions(); }

  // Endpoints in the participant's default partitions, or in `partitions`
  // (the world writes robot k's topics in partition "robot<k>").
  template <class PubSubType>
  Writer<PubSubType> makeWriter(const std::string& topic, const Qos& qos) {
    return Writer<PubSubType>(core_, topic, qos, core_->defaultPartitions());
  }
  template <class PubSubType>
  Writer<PubSubType> makeWriter(const std::string& topic, const Qos& qos,
                                const std::vector<std::string>& partitions) {
    return Writer<PubSubType>(core_, topic, qos, partitions);
  }
  template <class PubSubType>
  Reader<PubSubType> makeReader(const std::string& topic, const Qos& qos) {
    return Reader<PubSubType>(core_, topic, qos, core_->defaultPartitions());
  }
  template <class PubSubType>
  Reader<PubSubType> makeReader(const std::string& topic, const Qos& qos,
                                const std::vector<std::string>& partitions) {
    return Reader<PubSubType>(core_, topic, qos, partitions);
  }

  // The raw Fast DDS participant, for what this layer does not wrap
  // (include <fastdds/dds/domain/DomainParticipant.hpp> to use it).
  eprosima::fastdds::dds::DomainParticipant* native() const { return core_->participant(); }

 private:
  std::shared_ptr<detail::ParticipantCore> core_;
};

}  // namespace visform::dds
