#pragma once
// Angles: wrapping and conversions. All angles are radians.

#include <numbers>

namespace visform::core {

inline constexpr double kPi = std::numbers::pi;

// Wraps an angle to the half-open interval (-pi, pi].
double wrapAngle(double a);

// Smallest signed difference a - b, wrapped to (-pi, pi].
inline double angleDiff(double a, double b) { return wrapAngle(a - b); }

constexpr double deg2rad(double deg) { return deg * kPi / 180.0; }
constexpr double rad2deg(double rad) { return rad * 180.0 / kPi; }

}  // namespace visform::core
