// core::useLockstepScheduling: the calling thread and the threads it starts
// afterwards run under SCHED_BATCH, or with VISFORM_SCHED=normal as they
// were; fifo (withdrawn) and unknown values are input errors. Each case runs
// in a thread of its own (the policy is per thread), so the test process
// keeps its own.
#include <gtest/gtest.h>
#include <sched.h>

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
  int child = -1;
};

Seen runInThread() {
  Seen s;
  std::thread t([&] {
    s.policy = useLockstepScheduling();
    s.self = sched_getscheduler(0);
    std::thread c([&] { s.child = sched_getscheduler(0); });
    c.join();
  });
  t.join();
  return s;
}

class Scheduling : public ::testing::Test {
 protected:
  void TearDown() override { ::unsetenv("VISFORM_SCHED"); }
};

TEST_F(Scheduling, BatchByDefaultForTheThreadAndItsChildren) {
  ::unsetenv("VISFORM_SCHED");
  const Seen s = runInThread();
  EXPECT_EQ(s.policy, "batch");
  EXPECT_EQ(s.self, SCHED_BATCH);
  EXPECT_EQ(s.child, SCHED_BATCH);
  EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER);  // this thread untouched
}

TEST_F(Scheduling, EnvironmentLeavesThePolicyAlone) {
  ::setenv("VISFORM_SCHED", "normal", 1);
  const Seen s = runInThread();
  EXPECT_EQ(s.policy, "normal (VISFORM_SCHED=normal)");
  EXPECT_EQ(s.self, SCHED_OTHER);
  EXPECT_EQ(s.child, SCHED_OTHER);
}

std::string inputErrorOf(const char* value) {
  ::setenv("VISFORM_SCHED", value, 1);
  std::string what;
  std::thread t([&] {
    try {
      useLockstepScheduling();
    } catch (const InputError& e) {
      what = e.what();
    }
  });
  t.join();
  return what;
}

TEST_F(Scheduling, UnknownPolicyIsAnInputError) {
  EXPECT_NE(inputErrorOf("fast").find("VISFORM_SCHED='fast'"), std::string::npos);
  EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER);
}

TEST_F(Scheduling, FifoIsNotOffered) {
  EXPECT_NE(inputErrorOf("fifo").find("livelocked"), std::string::npos);
}

}  // namespace
}  // namespace visform::core
