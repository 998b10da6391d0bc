// Typed DDS reader, templated on a fastddsgen PubSubType. Made by
// Participant::makeReader; movable, not copyable. Every wait is bounded.
#pragma once

#include <chrono>
#include <condition_variable>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "visform/dds/detail/participant_core.hpp"
#include "visform/dds/error.hpp"
#include "visform/dds/qos.hpp"

namespace visform::dds {

namespace detail {

// Counts matched writers and alive writers (liveliness) for a reader.
class ReaderStatus : public eprosima::fastdds::dds::DataReaderListener {
 public:
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
    {
      std::lock_guard lock(mutex_);
      matched_ = status.current_count;
    }
    changed_.notify_all();
  }
  void on_liveliness_changed(eprosima::fastdds::dds::DataReader*,
                             const eprosima::fastdds::dds::LivelinessChangedStatus& status) override {
    std::lock_guard lock(mutex_);
    alive_ = status.alive_count;
  }
  int matched() const {
    std::lock_guard lock(mutex_);
    return matched_;
  }
  int alive() const {
    std::lock_guard lock(mutex_);
    return alive_;
  }
  bool waitFor(int atLeast, std::chrono::milliseconds timeout) const {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return matched_ >= atLeast; });
  }

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  int matched_ = 0;
  int alive_ = 0;
};

inline eprosima::fastrtps::Duration_t toDuration(std::chrono::nanoseconds d) {
  if (d.count() < 0) d = std::chrono::nanoseconds(0);
  const auto s = std::chrono::duration_cast<std::chrono::seconds>(d);
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(s.count()),
                                        static_cast<std::uint32_t>((d - s).count()));
}

}  // namespace detail

template <class PubSubType>
class Reader {
 public:
  using Message = typename PubSubType::type;

  Reader(std::shared_ptr<detail::ParticipantCore> core, const std::string& topic, const Qos& qos,
         const std::vector<std::string>& partitions)
      : core_(std::move(core)), topicName_(topic), status_(std::make_unique<detail::ReaderStatus>()) {
    auto* t = core_->topic(topic, new PubSubType());
    subscriber_ = core_->subscriber(partitions);
    using eprosima::fastdds::dds::StatusMask;
    reader_ = subscriber_->create_datareader(t, detail::ParticipantCore::readerQos(qos), status_.get(),
                                             StatusMask::subscription_matched() << StatusMask::liveliness_changed());
    if (reader_ == nullptr) throw DdsError(core_->name() + ": cannot create reader on " + topic);
  }
  ~Reader() { reset(); }
  Reader(Reader&& o) noexcept
      : core_(std::move(o.core_)),
        topicName_(std::move(o.topicName_)),
        status_(std::move(o.status_)),
        subscriber_(std::exchange(o.subscriber_, nullptr)),
        reader_(std::exchange(o.reader_, nullptr)) {}
  Reader& operator=(Reader&& o) noexcept {
    if (this != &o) {
      reset();
      core_ = std::move(o.core_);
      topicName_ = std::move(o.topicName_);
      status_ = std::move(o.status_);
      subscriber_ = std::exchange(o.subscriber_, nullptr);
      reader_ = std::exchange(o.reader_, nullptr);
    }
    return *this;
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // The oldest unread sample, or nullopt when there is none (never blocks).
  std::optional<Message> take() {
    Message message;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader_->take_next_sample(&message, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) return message;
    }
    return std::nullopt;
  }
  // Every unread sample, oldest first.
  std::vector<Message> takeAll() {
    std::vector<Message> out;
    while (auto m = take()) out.push_back(std::move(*m));
    return out;
  }
  // The newest unread sample (older unread ones are dropped), or nullopt.
  std::optional<Message> takeLatest() {
    std::optional<Message> last;
    while (auto m = take()) last = std::move(m);
    return last;
  }
  // Blocks at most `timeout` for a sample; nullopt on timeout.
  std::optional<Message> waitForSample(std::chrono::nanoseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      if (auto m = take()) return m;
      const auto left = deadline - std::chrono::steady_clock::now();
      if (left <= std::chrono::nanoseconds(0)) return std::nullopt;
      reader_->wait_for_unread_message(detail::toDuration(left));
    }
  }

  int matchedWriters() const { return status_->matched(); }
  // Writers whose liveliness is currently asserted (needs a liveliness lease in the Qos).
  int aliveWriters() const { return status_->alive(); }
  bool waitForWriters(int count, std::chrono::milliseconds timeout) const {
    return status_->waitFor(count, timeout);
  }
  const std::string& topic() const { return topicName_; }

 private:
  void reset() {
    if (reader_ != nullptr) {
      subscriber_->delete_datareader(reader_);
      reader_ = nullptr;
    }
  }

  std::shared_ptr<detail::ParticipantCore> core_;
  std::string topicName_;
  std::unique_ptr<detail::ReaderStatus> status_;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

}  // namespace visform::dds
