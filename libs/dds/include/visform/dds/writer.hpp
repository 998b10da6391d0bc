// Typed DDS writer, templated on a fastddsgen PubSubType
// (e.g. geometry_msgs::msg::dds_::TwistStamped_PubSubType). Made by
// Participant::makeWriter; movable, not copyable.
#pragma once

#include <chrono>
#include <condition_variable>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "visform/dds/detail/participant_core.hpp"
#include "visform/dds/error.hpp"
#include "visform/dds/qos.hpp"

namespace visform::dds {

namespace detail {

// Counts matched readers so writers can wait for them.
class MatchCounter : public eprosima::fastdds::dds::DataWriterListener {
 public:
  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& status) override {
    {
      std::lock_guard lock(mutex_);
      count_ = status.current_count;
    }
    changed_.notify_all();
  }
  int count() const {
    std::lock_guard lock(mutex_);
    return count_;
  }
  bool waitFor(int atLeast, std::chrono::milliseconds timeout) const {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return count_ >= atLeast; });
  }

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  int count_ = 0;
};

}  // namespace detail

template <class PubSubType>
class Writer {
 public:
  using Message = typename PubSubType::type;

  Writer(std::shared_ptr<detail::ParticipantCore> core, const std::string& topic, const Qos& qos,
         const std::vector<std::string>& partitions)
      : core_(std::move(core)), topicName_(topic), listener_(std::make_unique<detail::MatchCounter>()) {
    auto* t = core_->topic(topic, new PubSubType());
    publisher_ = core_->publisher(partitions);
    writer_ = publisher_->create_datawriter(t, detail::ParticipantCore::writerQos(qos), listener_.get(),
                                            eprosima::fastdds::dds::StatusMask::publication_matched());
    if (writer_ == nullptr) throw DdsError(core_->name() + ": cannot create writer on " + topic);
  }
  ~Writer() { reset(); }
  Writer(Writer&& o) noexcept
      : core_(std::move(o.core_)),
        topicName_(std::move(o.topicName_)),
        listener_(std::move(o.listener_)),
        publisher_(std::exchange(o.publisher_, nullptr)),
        writer_(std::exchange(o.writer_, nullptr)) {}
  Writer& operator=(Writer&& o) noexcept {
    if (this != &o) {
      reset();
      core_ = std::move(o.core_);
      topicName_ = std::move(o.topicName_);
      listener_ = std::move(o.listener_);
      publisher_ = std::exchange(o.publisher_, nullptr);
      writer_ = std::exchange(o.writer_, nullptr);
    }
    return *this;
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // False when DDS refused the sample (e.g. a reliable writer timed out).
  bool write(const Message& message) { return writer_->write(const_cast<Message*>(&message)); }

  int matchedReaders() const { return listener_->count(); }
  // True once at least `count` readers matched, false after `timeout`.
  bool waitForReaders(int count, std::chrono::milliseconds timeout) const {
    return listener_->waitFor(count, timeout);
  }
  const std::string& topic() const { return topicName_; }

 private:
  void reset() {
    if (writer_ != nullptr) {
      publisher_->delete_datawriter(writer_);
      writer_ = nullptr;
    }
  }

  std::shared_ptr<detail::ParticipantCore> core_;
  std::string topicName_;
  std::unique_ptr<detail::MatchCounter> listener_;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

}  // namespace visform::dds
