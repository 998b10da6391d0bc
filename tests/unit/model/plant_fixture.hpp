#pragma once
// Random leader/follower trajectories of the plant (eq 2.1) with constant F, T,
// and finite differences of the polar state along them.

#include <cmath>

#include <Eigen/Core>

#include "visform/core/angles.hpp"
#include "visform/core/rng.hpp"
#include "visform/model/polar_state.hpp"
#include "visform/model/unicycle.hpp"

namespace visform::model::testing {

inline constexpr SpeedLimits kNoLimits{1e9, 1e9};

// A robot state with its held inputs (F, T).
struct Driven {
  UnicycleState s;
  double F = 0.0;
  double T = 0.0;
  Eigen::Vector2d u() const { return {s.v, s.w}; }
  Eigen::Vector2d du() const { return {F, T}; }
};

// State after time t (t may be negative), fine RK4 steps.
inline UnicycleState at(const Driven& r, double t) {
  const int n = 50;
  UnicycleState s = r.s;
  for (int i = 0; i < n; ++i) s = rk4Step(s, r.F, r.T, t / n, kNoLimits);
  return s;
}

inline Driven randomRobot(core::Rng& rng, double x0, double y0) {
  Driven r;
  r.s = {x0, y0, rng.uniform(-core::kPi, core::kPi), rng.uniform(-1.5, 1.5), rng.uniform(-2, 2)};
  r.F = rng.uniform(-3, 3);
  r.T = rng.uniform(-3, 3);
  return r;
}

// A follower at the origin and a leader 0.6 to 3 m away.
inline Driven randomLeaderNear(core::Rng& rng, const Driven& follower) {
  const double dist = rng.uniform(0.6, 3.0), dir = rng.uniform(-core::kPi, core::kPi);
  return randomRobot(rng, follower.s.x + dist * std::cos(dir), follower.s.y + dist * std::sin(dir));
}

// Polar vector (ell, alpha, theta) at time t.
inline Eigen::Vector3d polarAt(const Driven& leader, const Driven& follower, double d, double t) {
  const auto p = leaderFollowerState(at(leader, t).pose(), at(follower, t).pose(), d);
  return {p.ell, p.alpha, p.theta};
}

inline Eigen::Vector3d wrappedDiff(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return {a(0) - b(0), core::angleDiff(a(1), b(1)), core::angleDiff(a(2), b(2))};
}

inline constexpr double kH = 2e-3;

// Central first and second differences of (ell, alpha, theta) at t = 0 with one
// Richardson step (error O(h^4)).
inline Eigen::Vector3d fdRateH(const Driven& leader, const Driven& follower, double d, double h) {
  return wrappedDiff(polarAt(leader, follower, d, h), polarAt(leader, follower, d, -h)) / (2 * h);
}
inline Eigen::Vector3d fdAccelH(const Driven& leader, const Driven& follower, double d, double h) {
  const Eigen::Vector3d p0 = polarAt(leader, follower, d, 0);
  return (wrappedDiff(polarAt(leader, follower, d, h), p0) -
          wrappedDiff(p0, polarAt(leader, follower, d, -h))) /
         (h * h);
}
inline Eigen::Vector3d fdRate(const Driven& leader, const Driven& follower, double d) {
  return (4 * fdRateH(leader, follower, d, kH / 2) - fdRateH(leader, follower, d, kH)) / 3;
}
inline Eigen::Vector3d fdAccel(const Driven& leader, const Driven& follower, double d) {
  return (4 * fdAccelH(leader, follower, d, kH / 2) - fdAccelH(leader, follower, d, kH)) / 3;
}

}  // namespace visform::model::testing
