#include "visform/dds/participant.hpp"

namespace visform::dds {

Participant::Participant(const ParticipantOptions& options)
    : core_(std::make_shared<detail::ParticipantCore>(options, nullptr)) {}

Participant::Participant(const ParticipantOptions& options,
                         eprosima::fastdds::dds::DomainParticipantListener* listener)
    : core_(std::make_shared<detail::ParticipantCore>(options, listener)) {}

Participant Participant::forRobot(int robot, const std::string& service) {
  return Participant(robotOptions(robot, service));
}

Participant Participant::named(const std::string& name, std::vector<std::string> partitions) {
  return Participant(namedOptions(name, std::move(partitions)));
}

}  // namespace visform::dds
