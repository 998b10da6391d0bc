// core::useLockstepScheduling: the calling thread and the threads it starts
// afterwards run under SCHED_BATCH, or with VISFORM_SCHED=fifo under
// SCHED_FIFO priority 1 where that is permitted (else SCHED_BATCH) behind the
// RLIMIT_RTTIME watchdog, or with VISFORM_SCHED=normal as they were. Each case
// runs in a thread of its own (the policy is per thread), so the test process
// keeps its own; the unprivileged case runs in a child process.
#include <gtest/gtest.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

#include "visform/core/error.hpp"
#include "visform/core/scheduling.hpp"

namespace visform::core {
namespace {

struct Seen {
  std::string policy;
  int self = -1;
  int self_priority = -1;
  int child = -1;
};

Seen runInThread() {
  Seen s;
  std::thread t([&] {
    s.policy = useLockstepScheduling();
    s.self = sched_getscheduler(0);
    sched_param p{};
    sched_getparam(0, &p);
    s.self_priority = p.sched_priority;
    std::thread c([&] { s.child = sched_getscheduler(0); });
    c.join();
  });
  t.join();
  return s;
}

bool fifoPermitted() {
  rlimit r{};
  return geteuid() == 0 || (getrlimit(RLIMIT_RTPRIO, &r) == 0 && r.rlim_cur >= 1);
}

class Scheduling : public ::testing::Test {
 protected:
  void TearDown() override {
    ::unsetenv("VISFORM_SCHED");
    ::unsetenv("VISFORM_RT_WATCHDOG_MS");
  }
};

TEST_F(Scheduling, BatchByDefaultForTheThreadAndItsChildren) {
  ::unsetenv("VISFORM_SCHED");
  const Seen s = runInThread();
  EXPECT_EQ(s.policy, "batch");
  EXPECT_EQ(s.self, SCHED_BATCH);
  EXPECT_EQ(s.child, SCHED_BATCH);
  EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER);  // this thread untouched
}

TEST_F(Scheduling, FifoForTheThreadAndItsChildrenWherePermitted) {
  ::setenv("VISFORM_SCHED", "fifo", 1);
  const Seen s = runInThread();
  if (fifoPermitted()) {
    EXPECT_EQ(s.policy, "fifo");
    EXPECT_EQ(s.self, SCHED_FIFO);
    EXPECT_EQ(s.self_priority, 1);
    EXPECT_EQ(s.child, SCHED_FIFO);
    rlimit r{};
    ASSERT_EQ(getrlimit(RLIMIT_RTTIME, &r), 0);
    EXPECT_GE(r.rlim_cur, 2'000'000U);  // µs: the watchdog is armed
    EXPECT_NE(r.rlim_max, RLIM_INFINITY);
  } else {
    EXPECT_EQ(s.policy.rfind("batch (fifo not permitted", 0), 0U) << s.policy;
    EXPECT_EQ(s.self, SCHED_BATCH);
    EXPECT_EQ(s.child, SCHED_BATCH);
  }
  EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER);  // this thread untouched
}

// The guard against a livelock: a fifo thread that spins without blocking is
// moved to SCHED_BATCH by the kernel's SIGXCPU once it has run the watchdog's
// CPU time, and goes on running. Bounded: the spin ends after 3 s regardless.
TEST_F(Scheduling, AFifoThreadThatSpinsIsDemotedToBatch) {
  if (!fifoPermitted()) GTEST_SKIP() << "SCHED_FIFO not permitted here";
  ::setenv("VISFORM_SCHED", "fifo", 1);
  ::setenv("VISFORM_RT_WATCHDOG_MS", "100", 1);
  const int before = realtimeDemotions();
  std::string policy;
  int during = -1, after = -1;
  double spun_s = 0.0;
  std::thread t([&] {
    policy = useLockstepScheduling();
    during = sched_getscheduler(0);
    const auto t0 = std::chrono::steady_clock::now();
    const auto limit = t0 + std::chrono::seconds(3);
    // No blocking call in here: sched_getscheduler returns at once.
    while (sched_getscheduler(0) == SCHED_FIFO && std::chrono::steady_clock::now() < limit) {
    }
    spun_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    after = sched_getscheduler(0);
  });
  t.join();
  EXPECT_EQ(policy, "fifo");
  EXPECT_EQ(during, SCHED_FIFO);
  EXPECT_EQ(after, SCHED_BATCH) << "still real time after " << spun_s << " s of spinning";
  EXPECT_EQ(realtimeDemotions(), before + 1);
  // The note says which thread and where it was: somewhere in this test's
  // spin loop (this binary, libc's sched_getscheduler, libstdc++'s or the
  // vDSO's clock).
  const std::string note = realtimeDemotionNote();
  EXPECT_NE(note.find("1 thread ran the real-time watchdog's CPU time"), std::string::npos) << note;
  EXPECT_NE(note.find("tid "), std::string::npos) << note;
  bool inTheLoop = false;
  for (const char* where : {"test_core", "libc.so", "libstdc++.so", "vdso"})
    inTheLoop = inTheLoop || note.find(where) != std::string::npos;
  EXPECT_TRUE(inTheLoop) << note;
  EXPECT_GE(spun_s, 0.08);  // not before its 100 ms of CPU
  EXPECT_LT(spun_s, 2.0);
}

TEST_F(Scheduling, WatchdogTimeFromTheEnvironment) {
  ::unsetenv("VISFORM_RT_WATCHDOG_MS");
  EXPECT_EQ(realtimeWatchdog(), std::chrono::milliseconds(2000));
  ::setenv("VISFORM_RT_WATCHDOG_MS", "250", 1);
  EXPECT_EQ(realtimeWatchdog(), std::chrono::milliseconds(250));
  for (const char* bad : {"0", "5", "abc", "100ms", "70000"}) {
    ::setenv("VISFORM_RT_WATCHDOG_MS", bad, 1);
    EXPECT_THROW(realtimeWatchdog(), InputError) << bad;
  }
}

TEST_F(Scheduling, FallsBackToBatchWhenFifoIsNotPermitted) {
  if (geteuid() != 0) GTEST_SKIP() << "covered by the fifo case when not root";
  // A child that gives up root and real-time rights: fifo is refused there.
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const rlimit none{0, 0};
    if (setrlimit(RLIMIT_RTPRIO, &none) != 0 || setgid(65534) != 0 || setuid(65534) != 0) _exit(10);
    ::setenv("VISFORM_SCHED", "fifo", 1);
    const std::string policy = useLockstepScheduling();
    if (policy.rfind("batch (fifo not permitted", 0) != 0) _exit(11);
    _exit(sched_getscheduler(0) == SCHED_BATCH ? 0 : 12);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "10: could not drop rights, 11: wrong answer, 12: not batch";
}

TEST_F(Scheduling, EnvironmentLeavesThePolicyAlone) {
  ::setenv("VISFORM_SCHED", "normal", 1);
  const Seen s = runInThread();
  EXPECT_EQ(s.policy, "normal (VISFORM_SCHED=normal)");
  EXPECT_EQ(s.self, SCHED_OTHER);
  EXPECT_EQ(s.child, SCHED_OTHER);
}

TEST_F(Scheduling, UnknownPolicyIsAnInputError) {
  ::setenv("VISFORM_SCHED", "fast", 1);
  std::string what;
  std::thread t([&] {
    try {
      useLockstepScheduling();
    } catch (const InputError& e) {
      what = e.what();
    }
  });
  t.join();
  EXPECT_NE(what.find("VISFORM_SCHED='fast'"), std::string::npos) << what;
  EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER);
}

}  // namespace
}  // namespace visform::core
