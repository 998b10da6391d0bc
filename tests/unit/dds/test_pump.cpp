// dds::Pump: never two runs at once, no kick left unserved, and kick() never
// waits (it is called from Fast DDS callbacks that hold a reader's lock).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "visform/dds/pump.hpp"

namespace visform::dds {
namespace {

TEST(Pump, RunsOnceAtATimeAndServesEveryKick) {
  std::atomic<int> inside{0}, overlaps{0}, queued{0}, served{0};
  Pump pump([&] {
    if (inside.fetch_add(1) != 0) overlaps.fetch_add(1);
    served.fetch_add(queued.exchange(0));  // takes everything that has come
    inside.fetch_sub(1);
  });
  std::vector<std::thread> threads;
  constexpr int kThreads = 4, kKicks = 20000;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&] {
      for (int i = 0; i < kKicks; ++i) {
        queued.fetch_add(1);  // a sample arrives ...
        pump.kick();          // ... and its callback kicks
      }
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(overlaps.load(), 0);
  EXPECT_EQ(queued.load(), 0);  // nothing left untaken
  EXPECT_EQ(served.load(), kThreads * kKicks);
}

// The race that matters: a kick that comes just as the running call ends.
// Many short rounds of two kicking threads; after each, nothing may be left.
TEST(Pump, NoKickLostAtTheEndOfARun) {
  std::atomic<int> queued{0};
  Pump pump([&] {
    queued.store(0);
    std::this_thread::yield();  // a run takes a moment
  });
  int lost_rounds = 0;
  for (int round = 0; round < 3000; ++round) {
    auto kicker = [&] {
      for (int i = 0; i < 3; ++i) {
        queued.fetch_add(1);
        pump.kick();
      }
    };
    std::thread a(kicker), b(kicker);
    a.join();
    b.join();
    if (queued.load() != 0) ++lost_rounds;
    queued.store(0);
  }
  EXPECT_EQ(lost_rounds, 0);
}

TEST(Pump, KickWhileBusyReturnsAndIsRunLater) {
  std::atomic<bool> release{false};
  std::atomic<int> runs{0};
  Pump pump([&] {
    if (runs.fetch_add(1) == 0)
      while (!release.load()) std::this_thread::yield();
  });
  std::thread first([&] { pump.kick(); });
  while (runs.load() == 0) std::this_thread::yield();
  const auto t0 = std::chrono::steady_clock::now();
  pump.kick();  // busy: must return at once
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(500));
  EXPECT_EQ(runs.load(), 1);
  release = true;
  first.join();
  EXPECT_EQ(runs.load(), 2);  // the running call ran it again for our kick
}

// A kick that finds the lock held by locked() (a service's main thread
// writing its status) returns at once and is served when locked() ends.
TEST(Pump, KickDuringLockedIsServedWhenItEnds) {
  std::atomic<int> runs{0};
  std::atomic<bool> inside{false}, release{false};
  Pump pump([&] { runs.fetch_add(1); });
  std::thread owner([&] {
    pump.locked([&] {
      inside = true;
      while (!release.load()) std::this_thread::yield();
    });
  });
  while (!inside.load()) std::this_thread::yield();
  pump.kick();  // the lock is taken: must return at once, without running
  EXPECT_EQ(runs.load(), 0);
  release = true;
  owner.join();
  EXPECT_EQ(runs.load(), 1);  // served by locked() on the owner's thread
  pump.locked([] {});
  EXPECT_EQ(runs.load(), 1);  // nothing pending: nothing run
}

TEST(Pump, AFailureIsKeptForTheOwnerAndStopsTheWork) {
  int runs = 0;
  Pump pump([&] {
    ++runs;
    throw std::runtime_error("bad frame");
  });
  std::thread t([&] { pump.kick(); });  // as a Fast DDS thread would: must not throw there
  t.join();
  pump.kick();
  EXPECT_EQ(runs, 1);
  try {
    pump.rethrowFailure();
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "bad frame");
  }
}

}  // namespace
}  // namespace visform::dds
