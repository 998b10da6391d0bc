// Clean shutdown on SIGINT/SIGTERM/SIGHUP. Construct one in main before creating any
// participant; services poll requested() or wait on waitFor(timeout) in their
// loop, then return from main so every DDS entity is destroyed in order.
// A second such signal ends the process immediately (default action).
#pragma once

#include <chrono>

namespace visform::dds {

class ShutdownSignal {
 public:
  ShutdownSignal();   // installs the handlers; one instance per process
  ~ShutdownSignal();  // restores the previous handlers
  ShutdownSignal(const ShutdownSignal&) = delete;
  ShutdownSignal& operator=(const ShutdownSignal&) = delete;

  bool requested() const;
  // Blocks until shutdown is requested or `timeout` passes; returns requested().
  bool waitFor(std::chrono::milliseconds timeout) const;
  // Requests shutdown from code (tests, a service that decides to stop).
  void request();
  // The signal that requested shutdown, 0 when request() did or none yet.
  int signalNumber() const;
};

}  // namespace visform::dds
