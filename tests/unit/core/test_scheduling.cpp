// core::useBatchScheduling: the calling thread and the threads it starts
// afterwards run under SCHED_BATCH; VISFORM_SCHED_BATCH=0 leaves them alone.
// Each case runs in a thread of its own, so the test process keeps its policy.
#include <gtest/gtest.h>
#include <sched.h>

#include <cstdlib>
#include <string>
#include <thread>

#include "visform/core/scheduling.hpp"

namespace visform::core {
namespace {

struct Seen {
  std::string why;
  int self = -1;
  int child = -1;
};

Seen runInThread() {
  Seen s;
  std::thread t([&] {
    s.why = useBatchScheduling();
    s.self = sched_getscheduler(0);
    std::thread c([&] { s.child = sched_getscheduler(0); });
    c.join();
  });
  t.join();
  return s;
}

TEST(Scheduling, BatchForTheThreadAndItsChildren) {
  ::unsetenv("VISFORM_SCHED_BATCH");
  const Seen s = runInThread();
  EXPECT_EQ(s.why, "");
  EXPECT_EQ(s.self, SCHED_BATCH);
  EXPECT_EQ(s.child, SCHED_BATCH);
  EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER);  // this thread untouched
}

TEST(Scheduling, EnvironmentTurnsItOff) {
  ::setenv("VISFORM_SCHED_BATCH", "0", 1);
  const Seen s = runInThread();
  ::unsetenv("VISFORM_SCHED_BATCH");
  EXPECT_EQ(s.why, "VISFORM_SCHED_BATCH=0");
  EXPECT_EQ(s.self, SCHED_OTHER);
  EXPECT_EQ(s.child, SCHED_OTHER);
}

}  // namespace
}  // namespace visform::core
