// Typed DDS writer, templated on a fastddsgen PubSubType
// (e.g. geometry_msgs::msg::dds_::TwistStamped_PubSubType). Made by
// Participant::makeWriter; movable, not copyable.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "visform/dds/detail/participant_core.hpp"
#include "visform/dds/qos.hpp"

namespace visform::dds {

template <class PubSubType>
class Writer {
 public:
  using Message = typename PubSubType::type;

  Writer(std::shared_ptr<detail::ParticipantCore> participant, const std::string& topic, const Qos& qos,
         const std::vector<std::string>& partitions)
      : core_(std::make_unique<detail::WriterCore>(std::move(participant), topic, new PubSubType(), qos,
                                                   partitions)) {}

  // False when DDS refused the sample (e.g. a reliable writer timed out).
  bool write(const Message& message) { return core_->write(&message); }

  int matchedReaders() const { return core_->matchedReaders(); }
  // Readers matched so far, ended ones included: a restarted reader adds one.
  int totalMatchedReaders() const { return core_->totalMatchedReaders(); }
  // True once at least `count` readers matched, false after `timeout`.
  bool waitForReaders(int count, std::chrono::milliseconds timeout) const {
    return core_->waitForReaders(count, timeout);
  }
  const std::string& topic() const { return core_->topic(); }

 private:
  std::unique_ptr<detail::WriterCore> core_;
};

}  // namespace visform::dds
