#include "visform/core/scheduling.hpp"

#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>

#include "visform/core/error.hpp"

namespace visform::core {

namespace {

std::atomic<int> g_demotions{0};

// SIGXCPU from RLIMIT_RTTIME: the kernel sends it while charging the thread
// that ran too long, and delivers it to that (running) thread, so demoting
// "this thread" demotes the spinner. Only async-signal-safe calls here.
void onRealtimeLimit(int /*sig*/) {
  const int saved = errno;
  sched_param p{};
  p.sched_priority = 0;
  syscall(SYS_sched_setscheduler, 0, SCHED_BATCH, &p);
  g_demotions.fetch_add(1, std::memory_order_relaxed);
  errno = saved;
}

// SCHED_FIFO 1 behind the RLIMIT_RTTIME guard (scheduling.hpp); returns an
// empty string on success, else why not.
std::string tryFifo() {
  const auto soft = static_cast<rlim_t>(realtimeWatchdog().count()) * 1000;  // µs
  const rlimit limit{soft, soft + 10'000'000};
  if (setrlimit(RLIMIT_RTTIME, &limit) != 0)
    return std::string("RLIMIT_RTTIME: ") + std::strerror(errno);
  struct sigaction sa {};
  sa.sa_handler = onRealtimeLimit;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  if (sigaction(SIGXCPU, &sa, nullptr) != 0) return std::string("SIGXCPU: ") + std::strerror(errno);
  sched_param p{};
  p.sched_priority = 1;
  if (sched_setscheduler(0, SCHED_FIFO, &p) != 0) return std::strerror(errno);
  return {};
}

}  // namespace

std::chrono::milliseconds realtimeWatchdog() {
  if (const char* env = std::getenv("VISFORM_RT_WATCHDOG_MS"); env != nullptr && *env != '\0') {
    char* end = nullptr;
    const long ms = std::strtol(env, &end, 10);
    if (*end != '\0' || ms < 10 || ms > 60'000)
      throw InputError(std::string("VISFORM_RT_WATCHDOG_MS='") + env + "': want 10..60000");
    return std::chrono::milliseconds(ms);
  }
  return std::chrono::milliseconds(2000);
}

int realtimeDemotions() { return g_demotions.load(std::memory_order_relaxed); }

std::string realtimeDemotionNote() {
  const int n = realtimeDemotions();
  if (n == 0) return {};
  return std::to_string(n) + (n == 1 ? " thread" : " threads") +
         " ran the real-time watchdog's CPU time without blocking and went on under "
         "SCHED_BATCH (a spin? core/scheduling.hpp)";
}

std::string useLockstepScheduling() {
  const char* env = std::getenv("VISFORM_SCHED");
  const std::string want = env == nullptr || *env == '\0' ? "batch" : env;
  if (want != "batch" && want != "fifo" && want != "normal")
    throw InputError("VISFORM_SCHED='" + want + "': want batch, fifo or normal");
  if (want == "normal") return "normal (VISFORM_SCHED=normal)";
  std::string note;
  if (want == "fifo") {
    const std::string why = tryFifo();
    if (why.empty()) return "fifo";
    note = " (fifo not permitted: " + why + ")";
  }
  sched_param p{};
  p.sched_priority = 0;
  if (sched_setscheduler(0, SCHED_BATCH, &p) != 0)
    return std::string("normal (sched_setscheduler: ") + std::strerror(errno) + ")";
  return "batch" + note;
}

}  // namespace visform::core
