#include "visform/control/safety_filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "visform/core/error.hpp"

// The filter is a control barrier function (CBF) in the sense of A. D. Ames,
// S. Coogan, M. Egerstedt, G. Notomista, K. Sreenath, P. Tabuada, "Control
// Barrier Functions: Theory and Applications", ECC 2019 (§II-B: a safe set
// {h >= 0} is forward invariant under any locally Lipschitz control with
// h_dot >= -gamma(h), gamma extended class-K; §III: the min-norm QP that
// enforces it), applied per pair of robots as in L. Wang, A. D. Ames,
// M. Egerstedt, "Safety Barrier Certificates for Collisions-Free Multirobot
// Systems", IEEE T-RO 33(3), 2017.
//
// Per neighbour j, with axle q_j and velocity nu_j, and the own axle a
// (heading e = (cos th, sin th)), r = a − q_j:
//   h_j     = |r| − D                       (D: safety.distance)
//   h_j_dot = r̂ᵀ (v e − nu_j)               (the unicycle: a_dot = v e)
// and the barrier condition h_j_dot >= −gamma h_j is linear in v alone (the
// same holds for the second barrier, the gap between the two box bodies along
// their best separating axis u (bodyGap): h = gap − kBodyGap, h_dot =
// uᵀ(v e − nu_j), with gamma·kBodyGapGammaScale; the axles' circle alone lets
// boxes offset diagonally overlap up to 0.68 m apart):
//   v k_j >= r̂ᵀ nu_j − gamma h_j,   k_j = r̂ᵀ e
// (k_j < 0: j ahead, an upper bound on v; k_j > 0: behind, a lower bound;
// k_j = 0: beside, v cannot change h_j and the condition is left out). The
// QP min (v − v_law)² over these and |v| <= vmax is one-dimensional: v_law
// clamped into the intersection of the bounds (closed form). omega is the
// law's: turning on the spot does not move the axle.
//
// Why not the look-ahead point p = a + delta e, a single integrator
// p_dot = R(th) (v, delta omega) (with delta = d the camera point c of §5.1),
// which would also steer: keeping the axle at D needs |p − q_j| >= D + delta
// from every direction, so a robot passing beside or behind at D + 0.1 already
// binds it. On the thesis' seven-robot circles (deploy/scenarios/thesis), whose
// robots pass each other at 0.60-0.83 m without touching, that filter
// intervened and moved settle times by up to 9 s; this one does not.
//
// Each robot takes the whole of every pair's constraint on itself (Wang et
// al. share it half and half between two robots that both run the filter):
// the other may be a blind formation leader, dead or paused. Against a
// standing robot (nu_j = 0) ahead, h_j decays at most exponentially (rate
// gamma): the robot stops at D and never crosses it; beside it (k_j = 0) it
// is not slowed. What it guarantees is limited to what the camera showed
// within `memory` s, and to what braking can do: a robot that comes from
// behind or from outside the field of view, or from the side, is kept off
// only by its own filter (a follower sees what lies ahead of it), and a
// formation leader has no camera: its followers keep clear of it, not it of
// them.

namespace visform::control {

namespace {

// Velocity estimate of a neighbour: finite differences of its sightings
// smoothed with this time constant [s] (vision jitters by centimetres per
// frame), and at most this fast [m/s].
constexpr double kVelocityTau = 0.3;
constexpr double kMaxNeighbourSpeed = 3.0;

}  // namespace

void NeighbourMemory::see(double t, const core::Pose2& own, double d, int id, double ell,
                          double alpha, double theta) {
  if (!std::isfinite(ell) || !std::isfinite(alpha) || !std::isfinite(theta)) return;
  // eq 5.1-5.4: the neighbour's axle is ell from the camera point c, at
  // bearing beta = alpha + theta from the own heading.
  const double bearing = own.theta + alpha + theta;
  const Eigen::Vector2d q =
      own.ahead(d) + ell * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
  auto it = entries_.find(id);
  if (it == entries_.end() || t - it->second.t_seen > memory_) {
    entries_[id] = {t, own.theta + theta, q, Eigen::Vector2d::Zero(), false};
    return;
  }
  Entry& e = it->second;
  e.heading = own.theta + theta;  // eq 5.3: theta = theta_j − theta_k
  const double gap = t - e.t_seen;
  if (gap <= 1e-9) {
    e.position = q;
    return;
  }
  const Eigen::Vector2d raw = (q - e.position) / gap;
  const double k = e.has_velocity ? 1.0 - std::exp(-gap / kVelocityTau) : 1.0;
  e.velocity += k * (raw - e.velocity);
  if (e.velocity.norm() > kMaxNeighbourSpeed) e.velocity *= kMaxNeighbourSpeed / e.velocity.norm();
  e.has_velocity = true;
  e.position = q;
  e.t_seen = t;
}

std::vector<Neighbour> NeighbourMemory::at(double t) {
  std::vector<Neighbour> out;
  for (auto it = entries_.begin(); it != entries_.end();) {
    const Entry& e = it->second;
    const double age = t - e.t_seen;
    if (age > memory_ + 1e-9) {
      it = entries_.erase(it);
      continue;
    }
    const double ahead = std::max(0.0, age);
    Neighbour n;
    n.id = it->first;
    n.position = e.position + e.velocity * ahead;
    n.velocity = e.velocity;
    n.in_view = age <= 1e-9;
    n.heading = e.heading;
    out.push_back(n);
    ++it;
  }
  return out;
}

double bodyGap(const Eigen::Vector2d& c1, double heading1, const Eigen::Vector2d& half1,
               const Eigen::Vector2d& c2, double heading2, const Eigen::Vector2d& half2,
               Eigen::Vector2d* axis) {
  const auto reach = [](const Eigen::Vector2d& half, double heading, const Eigen::Vector2d& u) {
    return half.x() * std::abs(std::cos(heading) * u.x() + std::sin(heading) * u.y()) +
           half.y() * std::abs(-std::sin(heading) * u.x() + std::cos(heading) * u.y());
  };
  const Eigen::Vector2d r = c1 - c2;
  double best = -std::numeric_limits<double>::infinity();
  for (double th : {heading1, heading1 + M_PI / 2, heading2, heading2 + M_PI / 2}) {
    Eigen::Vector2d u(std::cos(th), std::sin(th));
    if (r.dot(u) < 0) u = -u;
    const double gap = r.dot(u) - reach(half1, heading1, u) - reach(half2, heading2, u);
    if (gap > best) {
      best = gap;
      if (axis) *axis = u;
    }
  }
  return best;
}

SafetyFilter::SafetyFilter(const SafetyConfig& cfg, const RobotLimits& limits,
                           const Eigen::Vector2d& half_body)
    : cfg_(cfg), limits_(limits), half_body_(half_body) {
  if (!(cfg.distance > 0.0) || !(cfg.gamma > 0.0) || !(cfg.memory >= 0.0))
    throw core::InputError("safety: distance and gamma must be > 0, memory >= 0");
}

SafetyOutcome SafetyFilter::filter(const Command& nominal, const core::Pose2& own, double v,
                                   const std::vector<Neighbour>& neighbours, double dt) const {
  SafetyOutcome out;
  out.command = nominal;
  if (!cfg_.enabled) return out;
  const Eigen::Vector2d a = own.position();
  const Eigen::Vector2d e(std::cos(own.theta), std::sin(own.theta));
  double lo = -limits_.vmax, hi = limits_.vmax;
  double nearest = std::numeric_limits<double>::infinity();
  bool any = false;
  for (const Neighbour& n : neighbours) {
    const Eigen::Vector2d r = a - n.position;
    const double dist = r.norm();
    if (dist < nearest) {
      nearest = dist;
      out.closest = n.id;
    }
    if (dist > kNeighbourRange || dist < 1e-9) continue;
    // Two barriers per neighbour, each of the form h_dot = u.(v e − nu) >= −gamma h
    // along a unit u from it to us: the axles' distance (u = r̂), and the
    // bodies' gap along their best separating axis (u that axis).
    Eigen::Vector2d axis;
    const double gap = bodyGap(a, own.theta, half_body_, n.position, n.heading, n.half_body, &axis);
    struct Barrier {
      Eigen::Vector2d u;
      double h, gamma;
    };
    const Barrier barriers[] = {{r / dist, dist - cfg_.distance, cfg_.gamma},
                                {axis, gap - kBodyGap, kBodyGapGammaScale * cfg_.gamma}};
    for (const auto& [u, h, gamma] : barriers) {
      const double k = u.dot(e);
      if (std::abs(k) < kBesideCosine) continue;
      const double bound = (u.dot(n.velocity) - gamma * h) / k;
      if (k < 0)
        hi = std::min(hi, bound);
      else
        lo = std::max(lo, bound);
      any = true;
    }
  }
  out.min_distance = out.closest ? nearest : 0.0;
  if (!any) return out;
  // Bounds that leave nothing (closer than D to robots on both sides, or
  // coming from both): the middle, the least violation of the two.
  const double vf = lo <= hi ? std::clamp(nominal.v, lo, hi) : 0.5 * (lo + hi);
  if (std::abs(vf - nominal.v) <= kSafetyActiveTolerance) return out;
  out.active = true;
  out.command.v = std::clamp(vf, -limits_.vmax, limits_.vmax);
  // The dynamic plant's force that reaches the filtered velocity in one
  // period (eq 2.1, m = 1), within its limit; omega and its torque are the law's.
  out.command.F = std::clamp((out.command.v - v) / dt, -limits_.Fmax, limits_.Fmax);
  return out;
}

}  // namespace visform::control
