#include "visform/core/scheduling.hpp"

#include <cxxabi.h>
#include <dlfcn.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <ucontext.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include "visform/core/error.hpp"

namespace visform::core {

namespace {

std::atomic<int> g_demotions{0};

// Where the first demoted threads were when the limit hit: thread id and
// instruction pointer, for the note at the process's end (which library and
// function spun).
constexpr int kRemembered = 4;
std::array<std::atomic<long>, kRemembered> g_tids{};
std::array<std::atomic<std::uintptr_t>, kRemembered> g_pcs{};

// SIGXCPU from RLIMIT_RTTIME: the kernel sends it while charging the thread
// that ran too long, and delivers it to that (running) thread, so demoting
// "this thread" demotes the spinner. Only async-signal-safe calls here.
void onRealtimeLimit(int /*sig*/, siginfo_t* /*info*/, void* context) {
  const int saved = errno;
  sched_param p{};
  p.sched_priority = 0;
  syscall(SYS_sched_setscheduler, 0, SCHED_BATCH, &p);
  const int k = g_demotions.fetch_add(1, std::memory_order_relaxed);
  if (k < kRemembered) {
    g_tids[static_cast<std::size_t>(k)].store(syscall(SYS_gettid), std::memory_order_relaxed);
#if defined(__x86_64__)
    const auto* uc = static_cast<const ucontext_t*>(context);
    g_pcs[static_cast<std::size_t>(k)].store(
        static_cast<std::uintptr_t>(uc->uc_mcontext.gregs[REG_RIP]), std::memory_order_relaxed);
#else
    (void)context;
#endif
  }
  errno = saved;
}

// "tid 1234 (name) at libfoo.so+0x1a2b (symbol)" for a remembered demotion.
std::string describeDemotion(int k) {
  const long tid = g_tids[static_cast<std::size_t>(k)].load(std::memory_order_relaxed);
  const auto pc = g_pcs[static_cast<std::size_t>(k)].load(std::memory_order_relaxed);
  std::string out = "tid " + std::to_string(tid);
  std::ifstream comm("/proc/self/task/" + std::to_string(tid) + "/comm");
  if (std::string name; comm && std::getline(comm, name)) out += " (" + name + ")";
  if (pc == 0) return out;
  Dl_info dl{};
  if (dladdr(reinterpret_cast<void*>(pc), &dl) != 0 && dl.dli_fname != nullptr) {
    char offset[32];
    std::snprintf(offset, sizeof offset, "+0x%zx",
                  static_cast<std::size_t>(pc - reinterpret_cast<std::uintptr_t>(dl.dli_fbase)));
    out += std::string(" at ") + dl.dli_fname + offset;
    if (dl.dli_sname != nullptr) {
      int status = 0;
      char* pretty = abi::__cxa_demangle(dl.dli_sname, nullptr, nullptr, &status);
      out += std::string(" (") + (status == 0 && pretty ? pretty : dl.dli_sname) + ")";
      std::free(pretty);
    }
  }
  return out;
}

// SCHED_FIFO 1 behind the RLIMIT_RTTIME guard (scheduling.hpp); returns an
// empty string on success, else why not.
std::string tryFifo() {
  const auto soft = static_cast<rlim_t>(realtimeWatchdog().count()) * 1000;  // µs
  const rlimit limit{soft, soft + 10'000'000};
  if (setrlimit(RLIMIT_RTTIME, &limit) != 0)
    return std::string("RLIMIT_RTTIME: ") + std::strerror(errno);
  struct sigaction sa {};
  sa.sa_sigaction = onRealtimeLimit;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART | SA_SIGINFO;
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
  std::string out = std::to_string(n) + (n == 1 ? " thread" : " threads") +
                    " ran the real-time watchdog's CPU time without blocking and went on under "
                    "SCHED_BATCH (a spin? core/scheduling.hpp):";
  for (int k = 0; k < std::min(n, kRemembered); ++k) out += (k ? "; " : " ") + describeDemotion(k);
  return out;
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
