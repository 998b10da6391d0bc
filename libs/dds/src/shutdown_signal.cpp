#include "visform/dds/shutdown_signal.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <csignal>

#include "visform/dds/error.hpp"

namespace visform::dds {
namespace {

// Process-wide by nature: signals are delivered to the process.
std::atomic<bool> gRequested{false};
std::atomic<int> gSignal{0};
int gPipe[2] = {-1, -1};  // self-pipe: written once, never drained, so every waiter wakes
struct sigaction gOldInt {};
struct sigaction gOldTerm {};
struct sigaction gOldHup {};
std::atomic<bool> gInstalled{false};

void wake() {
  const char byte = 1;
  [[maybe_unused]] const auto n = ::write(gPipe[1], &byte, 1);
}

extern "C" void onSignal(int sig) {
  // Async-signal-safe only: atomics, write(2), sigaction(2).
  if (!gRequested.exchange(true)) {
    gSignal.store(sig);
    wake();
  }
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  ::sigaction(sig, &dfl, nullptr);  // a second signal ends the process
}

}  // namespace

ShutdownSignal::ShutdownSignal() {
  if (gInstalled.exchange(true)) throw DdsError("only one ShutdownSignal per process");
  gRequested = false;
  gSignal = 0;
  if (::pipe2(gPipe, O_CLOEXEC | O_NONBLOCK) != 0) throw DdsError("ShutdownSignal: pipe2 failed");
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &sa, &gOldInt);
  ::sigaction(SIGTERM, &sa, &gOldTerm);
  // SIGHUP too: a service started through `ssh -tt` (a multi-host run) gets it
  // when the launcher ends the ssh client, and should stop as cleanly as on SIGTERM.
  ::sigaction(SIGHUP, &sa, &gOldHup);
}

ShutdownSignal::~ShutdownSignal() {
  ::sigaction(SIGINT, &gOldInt, nullptr);
  ::sigaction(SIGTERM, &gOldTerm, nullptr);
  ::sigaction(SIGHUP, &gOldHup, nullptr);
  ::close(gPipe[0]);
  ::close(gPipe[1]);
  gPipe[0] = gPipe[1] = -1;
  gInstalled = false;
}

bool ShutdownSignal::requested() const { return gRequested.load(); }

bool ShutdownSignal::waitFor(std::chrono::milliseconds timeout) const {
  if (requested()) return true;
  pollfd fd{gPipe[0], POLLIN, 0};
  ::poll(&fd, 1, static_cast<int>(timeout.count()));
  return requested();
}

void ShutdownSignal::request() {
  if (!gRequested.exchange(true)) wake();
}

int ShutdownSignal::signalNumber() const { return gSignal.load(); }

}  // namespace visform::dds
