#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <thread>

#include "visform/dds/error.hpp"
#include "visform/dds/shutdown_signal.hpp"

namespace visform::dds {
namespace {

using std::chrono::milliseconds;

TEST(ShutdownSignal, WaitTimesOutWhenNothingHappens) {
  ShutdownSignal s;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(s.waitFor(milliseconds(50)));
  EXPECT_GE(std::chrono::steady_clock::now() - t0, milliseconds(45));
  EXPECT_FALSE(s.requested());
}

TEST(ShutdownSignal, SigtermWakesWaiter) {
  ShutdownSignal s;
  std::thread t([] {
    std::this_thread::sleep_for(milliseconds(30));
    ::kill(::getpid(), SIGTERM);
  });
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_TRUE(s.waitFor(milliseconds(5000)));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, milliseconds(2000));
  t.join();
  EXPECT_TRUE(s.requested());
  EXPECT_EQ(s.signalNumber(), SIGTERM);
  EXPECT_TRUE(s.waitFor(milliseconds(0)));  // stays requested
}

// A service started through `ssh -tt` (multi-host) gets SIGHUP when the launcher ends ssh.
TEST(ShutdownSignal, SighupRequestsShutdownToo) {
  ShutdownSignal s;
  ::kill(::getpid(), SIGHUP);
  EXPECT_TRUE(s.waitFor(milliseconds(2000)));
  EXPECT_EQ(s.signalNumber(), SIGHUP);
}

TEST(ShutdownSignal, RequestFromCode) {
  ShutdownSignal s;
  s.request();
  EXPECT_TRUE(s.waitFor(milliseconds(1000)));
  EXPECT_EQ(s.signalNumber(), 0);
}

TEST(ShutdownSignal, OnlyOnePerProcess) {
  ShutdownSignal s;
  EXPECT_THROW(ShutdownSignal second, DdsError);
}

}  // namespace
}  // namespace visform::dds
