// WriterCore / ReaderCore: the untyped Fast DDS endpoints behind Writer<T>
// and Reader<T>, with listeners that count matches for bounded waits.
#include <condition_variable>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <functional>
#include <mutex>

#include "participant_impl.hpp"
#include "visform/dds/error.hpp"

namespace visform::dds::detail {
namespace fdds = eprosima::fastdds::dds;

namespace {

// Matched (and alive) peer counts, updated from Fast DDS listener threads.
class MatchState {
 public:
  void setMatched(int n, int total) {
    {
      std::lock_guard lock(mutex_);
      matched_ = n;
      total_ = total;
    }
    changed_.notify_all();
  }
  void setAlive(int n) {
    std::lock_guard lock(mutex_);
    alive_ = n;
  }
  int matched() const {
    std::lock_guard lock(mutex_);
    return matched_;
  }
  int total() const {
    std::lock_guard lock(mutex_);
    return total_;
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
  int total_ = 0;  // matches ever: a restarted peer (a fresh GUID) adds one
  int alive_ = 0;
};

class WriterListener : public fdds::DataWriterListener {
 public:
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& status) override {
    state.setMatched(status.current_count, status.total_count);
  }
  MatchState state;
};

class ReaderListener : public fdds::DataReaderListener {
 public:
  void on_data_available(fdds::DataReader*) override {
    std::lock_guard lock(callback_mutex);
    if (on_data) on_data();
  }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& status) override {
    state.setMatched(status.current_count, status.total_count);
  }
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& status) override {
    state.setAlive(status.alive_count);
  }
  MatchState state;
  // ReaderCore::onData; held while the callback runs, so that clearing it
  // waits for a running one.
  std::mutex callback_mutex;
  std::function<void()> on_data;
};

}  // namespace

struct WriterCore::Impl {
  std::shared_ptr<ParticipantCore> participant;  // keeps the DDS participant alive
  std::string topic;
  WriterListener listener;
  fdds::Publisher* publisher = nullptr;
  fdds::DataWriter* writer = nullptr;
};

WriterCore::WriterCore(std::shared_ptr<ParticipantCore> participant, const std::string& topic,
                       fdds::TopicDataType* type, const Qos& qos, const std::vector<std::string>& partitions)
    : impl_(std::make_unique<Impl>()) {
  impl_->participant = std::move(participant);
  impl_->topic = topic;
  auto& p = impl_->participant->impl();
  auto* t = p.topic(topic, type);
  impl_->publisher = p.publisher(partitions);
  impl_->writer = impl_->publisher->create_datawriter(t, writerQos(qos), &impl_->listener,
                                                      fdds::StatusMask::publication_matched());
  if (impl_->writer == nullptr) throw DdsError(p.name + ": cannot create writer on " + topic);
}

WriterCore::~WriterCore() { impl_->publisher->delete_datawriter(impl_->writer); }

bool WriterCore::write(const void* sample) { return impl_->writer->write(const_cast<void*>(sample)); }
int WriterCore::matchedReaders() const { return impl_->listener.state.matched(); }
int WriterCore::totalMatchedReaders() const { return impl_->listener.state.total(); }
bool WriterCore::waitForReaders(int count, std::chrono::milliseconds timeout) const {
  return impl_->listener.state.waitFor(count, timeout);
}
const std::string& WriterCore::topic() const { return impl_->topic; }

struct ReaderCore::Impl {
  std::shared_ptr<ParticipantCore> participant;
  std::string topic;
  ReaderListener listener;
  fdds::Subscriber* subscriber = nullptr;
  fdds::DataReader* reader = nullptr;
};

ReaderCore::ReaderCore(std::shared_ptr<ParticipantCore> participant, const std::string& topic,
                       fdds::TopicDataType* type, const Qos& qos, const std::vector<std::string>& partitions)
    : impl_(std::make_unique<Impl>()) {
  impl_->participant = std::move(participant);
  impl_->topic = topic;
  auto& p = impl_->participant->impl();
  auto* t = p.topic(topic, type);
  impl_->subscriber = p.subscriber(partitions);
  fdds::DataReaderQos rq = readerQos(qos);
  if (!p.reader_udp_address.empty())
    rq.endpoint().unicast_locator_list.push_back(freeUdpLocator(p.reader_udp_address));
  else if (!p.reader_unicast.empty())
    rq.endpoint().unicast_locator_list = p.reader_unicast;
  impl_->reader = impl_->subscriber->create_datareader(
      t, rq, &impl_->listener,
      fdds::StatusMask::subscription_matched() << fdds::StatusMask::liveliness_changed());
  if (impl_->reader == nullptr) throw DdsError(p.name + ": cannot create reader on " + topic);
}

ReaderCore::~ReaderCore() { impl_->subscriber->delete_datareader(impl_->reader); }

bool ReaderCore::takeNext(void* sample) {
  fdds::SampleInfo info;
  while (impl_->reader->take_next_sample(sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) return true;  // skip dispose/unregister notices
  }
  return false;
}

void ReaderCore::onData(std::function<void()> callback) {
  const bool on = static_cast<bool>(callback);
  {
    std::lock_guard lock(impl_->listener.callback_mutex);
    impl_->listener.on_data = std::move(callback);
  }
  auto mask = fdds::StatusMask::subscription_matched() << fdds::StatusMask::liveliness_changed();
  if (on) mask << fdds::StatusMask::data_available();
  impl_->reader->set_listener(&impl_->listener, mask);
}

void ReaderCore::waitForUnread(std::chrono::nanoseconds timeout) {
  impl_->reader->wait_for_unread_message(toDuration(timeout));
}

int ReaderCore::matchedWriters() const { return impl_->listener.state.matched(); }
int ReaderCore::totalMatchedWriters() const { return impl_->listener.state.total(); }
int ReaderCore::aliveWriters() const { return impl_->listener.state.alive(); }
bool ReaderCore::waitForWriters(int count, std::chrono::milliseconds timeout) const {
  return impl_->listener.state.waitFor(count, timeout);
}
const std::string& ReaderCore::topic() const { return impl_->topic; }

}  // namespace visform::dds::detail
