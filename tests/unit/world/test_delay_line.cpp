// The world's emulated link delay (visform/world/delay_line.hpp): hold
// times, order, the seeded jitter.
#include <gtest/gtest.h>

#include <chrono>
#include <vector>

#include "visform/world/delay_line.hpp"

using namespace visform;
using namespace visform::world;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

namespace {
const Clock::time_point kT0 = Clock::time_point{} + std::chrono::hours(1);
}

TEST(DelayLine, HoldsEachItemForTheDelay) {
  DelayLine<int> line(0.020, 0.0, core::Rng(1));
  EXPECT_TRUE(line.active());
  line.push(1, kT0);
  EXPECT_FALSE(line.takeLatest(kT0 + milliseconds(19)));
  EXPECT_EQ(line.takeLatest(kT0 + milliseconds(20)), 1);
  EXPECT_FALSE(line.takeLatest(kT0 + milliseconds(40)));
}

TEST(DelayLine, TakesTheNewestReadyItemAndKeepsLaterOnes) {
  DelayLine<int> line(0.010, 0.0, core::Rng(1));
  line.push(1, kT0);
  line.push(2, kT0 + milliseconds(2));
  line.push(3, kT0 + milliseconds(30));
  EXPECT_EQ(line.takeLatest(kT0 + milliseconds(15)), 2);
  EXPECT_EQ(line.held(), 1u);
  EXPECT_EQ(line.takeLatest(kT0 + milliseconds(40)), 3);
}

TEST(DelayLine, NoDelayIsInactiveAndPassesAtOnce) {
  DelayLine<int> line(0.0, 0.0, core::Rng(1));
  EXPECT_FALSE(line.active());
  line.push(7, kT0);
  EXPECT_EQ(line.takeLatest(kT0), 7);
}

// Jitter: the same seed gives the same hold times; they spread around the
// delay, are never negative, and never reorder items.
TEST(DelayLine, SeededJitterIsRepeatableAndKeepsOrder) {
  auto holds = [](std::uint64_t seed) {
    DelayLine<int> line(0.020, 0.005, core::Rng(seed));
    std::vector<double> out;
    for (int k = 0; k < 200; ++k) {
      const auto at = kT0 + milliseconds(100 * k);  // far apart: one item held at a time
      line.push(k, at);
      auto t = at;
      while (!line.takeLatest(t)) t += std::chrono::microseconds(100);
      out.push_back(std::chrono::duration<double>(t - at).count());
    }
    return out;
  };
  const auto a = holds(5), b = holds(5), c = holds(6);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  double mean = 0, lo = 1, hi = 0;
  for (double h : a) {
    mean += h / a.size();
    lo = std::min(lo, h);
    hi = std::max(hi, h);
  }
  EXPECT_NEAR(mean, 0.020, 0.002);
  EXPECT_GE(lo, 0.0);
  EXPECT_GT(hi - lo, 0.010);  // the jitter is there

  DelayLine<int> line(0.020, 0.050, core::Rng(3));  // jitter larger than the delay
  for (int k = 0; k < 50; ++k) line.push(k, kT0 + milliseconds(k));
  int last = -1;
  for (auto t = kT0; t < kT0 + std::chrono::seconds(2); t += milliseconds(1))
    if (auto v = line.takeLatest(t)) {
      EXPECT_GT(*v, last);
      last = *v;
    }
  EXPECT_EQ(last, 49);
}
