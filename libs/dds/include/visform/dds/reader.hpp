// Typed DDS reader, templated on a fastddsgen PubSubType. Made by
// Participant::makeReader; movable, not copyable. Every wait is bounded.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "visform/dds/detail/participant_core.hpp"
#include "visform/dds/qos.hpp"

namespace visform::dds {

template <class PubSubType>
class Reader {
 public:
  using Message = typename PubSubType::type;

  Reader(std::shared_ptr<detail::ParticipantCore> participant, const std::string& topic, const Qos& qos,
         const std::vector<std::string>& partitions)
      : core_(std::make_unique<detail::ReaderCore>(std::move(participant), topic, new PubSubType(), qos,
                                                   partitions)) {}

  // The oldest unread sample, or nullopt when there is none (never blocks).
  std::optional<Message> take() {
    Message message;
    if (core_->takeNext(&message)) return message;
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
      core_->waitForUnread(left);
    }
  }

  // Calls `callback` on Fast DDS's receive thread whenever samples arrive
  // (take them there), instead of a thread of ours waking to wait for them:
  // one thread hand-off fewer per sample. With receive_over_udp each reader
  // has a receive thread of its own, so the callback may wait (bounded) for
  // another reader's samples. An empty callback switches it off, after a
  // running call has ended. The callback must not outlive what it uses:
  // switch it off first.
  void onData(std::function<void()> callback) { core_->onData(std::move(callback)); }

  int matchedWriters() const { return core_->matchedWriters(); }
  // Writers matched so far, ended ones included: a restarted writer adds one.
  int totalMatchedWriters() const { return core_->totalMatchedWriters(); }
  // Writers whose liveliness is currently asserted (needs a liveliness lease in the Qos).
  int aliveWriters() const { return core_->aliveWriters(); }
  bool waitForWriters(int count, std::chrono::milliseconds timeout) const {
    return core_->waitForWriters(count, timeout);
  }
  const std::string& topic() const { return core_->topic(); }

 private:
  std::unique_ptr<detail::ReaderCore> core_;
};

}  // namespace visform::dds
