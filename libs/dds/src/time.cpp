#include "visform/dds/time.hpp"

#include <cmath>

namespace visform::dds {
namespace {
constexpr std::int64_t kNsPerS = 1'000'000'000;
}

Time toTime(std::int64_t nanoseconds) {
  std::int64_t sec = nanoseconds / kNsPerS;
  std::int64_t ns = nanoseconds % kNsPerS;
  if (ns < 0) {
    ns += kNsPerS;
    --sec;
  }
  Time t;
  t.sec(static_cast<std::int32_t>(sec));
  t.nanosec(static_cast<std::uint32_t>(ns));
  return t;
}

std::int64_t toNanoseconds(const Time& t) { return std::int64_t{t.sec()} * kNsPerS + t.nanosec(); }

double toSeconds(const Time& t) { return static_cast<double>(t.sec()) + 1e-9 * t.nanosec(); }

Time fromSeconds(double seconds) { return toTime(std::llround(seconds * 1e9)); }

}  // namespace visform::dds
