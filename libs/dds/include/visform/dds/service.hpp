// What every robot service shares around its own work: the status topic
// (rt/robot<k>/status) and the main thread that keeps it written while the
// work runs in a Pump on Fast DDS's receive threads.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "visform/dds/participant.hpp"
#include "visform/dds/pump.hpp"
#include "visform/dds/shutdown_signal.hpp"

namespace visform::dds {

// How often a service writes its status: within qos::status()'s liveliness
// lease (1 s) with room for one late write.
inline constexpr std::chrono::milliseconds kStatusPeriod{500};

// A service whose world's writers stay unmatched this long ends by itself
// (the world was killed: noticed when its lease runs out; or it stopped and
// nobody stopped the service).
inline constexpr std::chrono::seconds kWorldGoneGrace{3};

// What a service reports in one status sample.
struct ServiceState {
  std::int64_t stamp_ns = 0;  // sim time of the newest tick it handled
  std::string mode;           // e.g. "tracking", "lf"
  std::string message;        // detail; empty when fine
};

// Robot k's status writer for one service ("vision", "controller"), with its
// heartbeat count (one more per sample).
class StatusWriter {
 public:
  StatusWriter(Participant& participant, int robot, std::string service);
  ~StatusWriter();
  StatusWriter(StatusWriter&&) noexcept;
  void write(const ServiceState& state);
  // True once at least `count` readers (a launcher's) matched, false after `timeout`.
  bool waitForReaders(int count, std::chrono::milliseconds timeout) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A service's main thread until shutdown is requested. Its work runs in
// `pump`, kicked from the readers' onData callbacks (set before this is
// called); this thread kicks it too, every 100 ms (samples from before the
// callbacks were set, and the work's own timeouts), rethrows what the work
// threw, and every kStatusPeriod writes `state()` under the pump's lock.
// On the way out, also when the work threw, `stopCallbacks` unsets the
// callbacks (no callback may outlive the service); then, unless rethrowing,
// a last status says "shutting down".
void serve(Pump& pump, const ShutdownSignal& shutdown, StatusWriter& status,
           const std::function<ServiceState()>& state,
           const std::function<void()>& stopCallbacks);

}  // namespace visform::dds
