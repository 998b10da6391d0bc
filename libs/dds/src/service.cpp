#include "visform/dds/service.hpp"

#include <visform/msg/ServiceStatusPubSubTypes.h>

#include "visform/dds/qos.hpp"
#include "visform/dds/time.hpp"
#include "visform/dds/topics.hpp"

namespace visform::dds {

using Clock = std::chrono::steady_clock;

struct StatusWriter::Impl {
  Writer<visform::msg::ServiceStatusPubSubType> writer;
  int robot;
  std::string service;
  std::uint64_t heartbeat = 0;
};

StatusWriter::StatusWriter(Participant& participant, int robot, std::string service)
    : impl_(new Impl{participant.makeWriter<visform::msg::ServiceStatusPubSubType>(
                         topics::status(robot), qos::status()),
                     robot, std::move(service)}) {}

StatusWriter::~StatusWriter() = default;
StatusWriter::StatusWriter(StatusWriter&&) noexcept = default;

void StatusWriter::write(const ServiceState& state) {
  visform::msg::ServiceStatus s;
  s.stamp(toTime(state.stamp_ns));
  s.robot(static_cast<std::uint32_t>(impl_->robot));
  s.service(impl_->service);
  s.mode(state.mode);
  s.message(state.message);
  s.heartbeat(++impl_->heartbeat);
  impl_->writer.write(s);
}

bool StatusWriter::waitForReaders(int count, std::chrono::milliseconds timeout) const {
  return impl_->writer.waitForReaders(count, timeout);
}

void serve(Pump& pump, const ShutdownSignal& shutdown, StatusWriter& status,
           const std::function<ServiceState()>& state,
           const std::function<void()>& stopCallbacks) {
  auto next_status = Clock::now();
  try {
    while (!shutdown.requested()) {
      pump.kick();
      pump.rethrowFailure();
      pump.locked([&] {
        if (Clock::now() >= next_status) {
          status.write(state());
          next_status = Clock::now() + kStatusPeriod;
        }
      });
      shutdown.waitFor(std::chrono::milliseconds(100));
    }
  } catch (...) {
    stopCallbacks();
    throw;
  }
  stopCallbacks();
  pump.locked([&] {
    ServiceState last = state();
    last.message = "shutting down";
    status.write(last);
  });
}

}  // namespace visform::dds
