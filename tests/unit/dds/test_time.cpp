#include <gtest/gtest.h>

#include "visform/dds/time.hpp"

namespace visform::dds {
namespace {

TEST(Time, RoundTripsNanoseconds) {
  for (std::int64_t ns : {0LL, 1LL, 999'999'999LL, 1'000'000'000LL, 12'345'678'901LL, -1LL, -1'500'000'000LL}) {
    const Time t = toTime(ns);
    EXPECT_LT(t.nanosec(), 1'000'000'000u);
    EXPECT_EQ(toNanoseconds(t), ns);
  }
  const Time t = toTime(-1'500'000'000LL);
  EXPECT_EQ(t.sec(), -2);
  EXPECT_EQ(t.nanosec(), 500'000'000u);
}

TEST(Time, Seconds) {
  EXPECT_DOUBLE_EQ(toSeconds(toTime(2'250'000'000LL)), 2.25);
  EXPECT_EQ(toNanoseconds(fromSeconds(0.03)), 30'000'000);
  EXPECT_EQ(toNanoseconds(fromSeconds(100.01)), 100'010'000'000);
}

}  // namespace
}  // namespace visform::dds
