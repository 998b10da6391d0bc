// Sim-time stamps: builtin_interfaces Time_ <-> integer nanoseconds / seconds.
#pragma once

#include <builtin_interfaces/msg/Time.h>

#include <cstdint>

namespace visform::dds {

using Time = builtin_interfaces::msg::dds_::Time_;

Time toTime(std::int64_t nanoseconds);  // negative times floor to the second below
std::int64_t toNanoseconds(const Time& t);
double toSeconds(const Time& t);
Time fromSeconds(double seconds);  // rounded to the nearest nanosecond

}  // namespace visform::dds
