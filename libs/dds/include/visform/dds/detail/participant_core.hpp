// Internal: the Fast DDS participant and its publishers/subscribers per
// partition set, and the untyped endpoint cores behind Writer<T>/Reader<T>.
// Fast DDS's entity headers stay in the .cpp files: they declare a global
// `namespace dds` that would make `dds::` ambiguous in any file doing
// `using namespace visform;`, and they are slow to compile.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "visform/dds/domain.hpp"
#include "visform/dds/qos.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipant;
class DomainParticipantListener;
class TopicDataType;
}  // namespace eprosima::fastdds::dds

namespace visform::dds::detail {

class ParticipantCore {
 public:
  ParticipantCore(const ParticipantOptions& options, eprosima::fastdds::dds::DomainParticipantListener* listener);
  ~ParticipantCore();
  ParticipantCore(const ParticipantCore&) = delete;
  ParticipantCore& operator=(const ParticipantCore&) = delete;

  const std::string& name() const;
  int domain() const;
  const std::vector<std::string>& defaultPartitions() const;
  eprosima::fastdds::dds::DomainParticipant* participant() const;

  struct Impl;
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

// Untyped writer: `sample` points to the PubSubType's `type`.
class WriterCore {
 public:
  // Takes ownership of `type` (registered once per participant).
  WriterCore(std::shared_ptr<ParticipantCore> participant, const std::string& topic,
             eprosima::fastdds::dds::TopicDataType* type, const Qos& qos, const std::vector<std::string>& partitions);
  ~WriterCore();
  WriterCore(const WriterCore&) = delete;
  WriterCore& operator=(const WriterCore&) = delete;

  bool write(const void* sample);
  int matchedReaders() const;
  int totalMatchedReaders() const;
  bool waitForReaders(int count, std::chrono::milliseconds timeout) const;
  const std::string& topic() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Untyped reader.
class ReaderCore {
 public:
  ReaderCore(std::shared_ptr<ParticipantCore> participant, const std::string& topic,
             eprosima::fastdds::dds::TopicDataType* type, const Qos& qos, const std::vector<std::string>& partitions);
  ~ReaderCore();
  ReaderCore(const ReaderCore&) = delete;
  ReaderCore& operator=(const ReaderCore&) = delete;

  // Fills `sample` with the oldest unread valid sample; false when none.
  bool takeNext(void* sample);
  // Blocks until an unread sample may be there or `timeout` passes.
  void waitForUnread(std::chrono::nanoseconds timeout);
  // Calls `callback` on Fast DDS's receive thread when samples arrive (empty:
  // no callback; returns once a running call has ended).
  void onData(std::function<void()> callback);
  int matchedWriters() const;
  int totalMatchedWriters() const;
  int aliveWriters() const;
  bool waitForWriters(int count, std::chrono::milliseconds timeout) const;
  const std::string& topic() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace visform::dds::detail
