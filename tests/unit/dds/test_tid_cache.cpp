// The gettid cache must be bound in a DDS program and must answer exactly
// what the kernel answers, per thread and after fork().
#include <gtest/gtest.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <set>
#include <thread>
#include <vector>

#include "visform/dds/tid_cache.hpp"

namespace {

long viaSyscall() { return syscall(SYS_gettid); }  // what libfastrtps calls

TEST(TidCache, BoundInDdsPrograms) {
  if (const char* v = std::getenv("VISFORM_TID_CACHE"); v != nullptr && std::string(v) == "0")
    GTEST_SKIP() << "VISFORM_TID_CACHE=0";
  EXPECT_TRUE(visform::dds::tidCacheActive());
}

TEST(TidCache, EachThreadGetsItsOwnId) {
  std::vector<long> cached(6), real(6);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < cached.size(); ++i)
    threads.emplace_back([&, i] {
      viaSyscall();  // fill the cache
      cached[i] = viaSyscall();
      real[i] = gettid();  // glibc's gettid() enters the kernel itself
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(cached, real);
  EXPECT_EQ(std::set<long>(cached.begin(), cached.end()).size(), cached.size());
  EXPECT_EQ(viaSyscall(), gettid());
}

TEST(TidCache, ForkedChildSeesItsNewId) {
  const long parent = viaSyscall();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) _exit(viaSyscall() == gettid() && viaSyscall() != parent ? 0 : 1);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

TEST(TidCache, OtherSyscallsAreForwarded) {
  EXPECT_EQ(syscall(SYS_getpid), getpid());
  EXPECT_EQ(syscall(SYS_getppid), getppid());
  EXPECT_EQ(syscall(-1), -1);  // no such call: the kernel's ENOSYS comes back
  EXPECT_EQ(errno, ENOSYS);
}

}  // namespace
