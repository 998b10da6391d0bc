#include "visform/control/safety_filter.hpp"

#include <algorithm>
#include <array>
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
// (heading e = (cos th, sin th)), r = a − q_j, two kinds of barrier, each
// h_dot >= −gamma h linear in the command (v, omega):
//   the axles:  h = |r| − D (D: safety.distance), h_dot = r̂ᵀ(v e − nu_j):
//               v r̂ᵀe >= r̂ᵀnu_j − gamma h          (omega cannot move the axle)
//   the bodies: for each own corner c = a + R(th) o, h = dist(c, box_j) −
//               kBodyGap, c_dot = v e + omega J (c − a) (J: +90°), n the
//               distance's gradient: v nᵀe + omega nᵀJ(c − a) >= nᵀnu_j − gamma' h;
//               and for each corner p of box_j against the own box (nearest
//               point b, moving at v e + omega J (b − a)) the same with the
//               sign turned. The distance of two boxes is a corner's of one to
//               the other, so these keep the bodies apart; gamma' =
//               kBodyGapGammaScale gamma: the last resort, where corners reach
//               past D (boxes offset diagonally overlap up to 0.68 m apart).
// The camera offset d makes the camera point a single integrator in (v,
// omega) (§5.1); a corner is the same with its own offset, which is why the
// corners let the filter steer (turn a corner away) and not only brake. The
// QP min (v − v_law)² + rho² (omega − omega_law)² (rho: half the body's
// diagonal, so that a change of omega costs what the corner's speed change
// costs) over these, |v| <= vmax, |omega| <= wmax and, for a robot whose camera
// looks ahead (Rear::Unseen), v >= 0, has two unknowns: solveSafetyQp
// enumerates its active sets (closed form per set). A barrier whose gradient
// in (v, omega) vanishes (beside, k = 0) cannot be helped and is left out.
//
// Why the corners and not one look-ahead point p = a + delta e (also a single
// integrator, p_dot = R(th)(v, delta omega)): keeping the axle at D needs |p −
// q_j| >= D + delta from every direction, so a robot passing beside or behind
// at D + 0.1 already binds it. On the thesis' seven-robot circles
// (deploy/scenarios/thesis), whose robots pass each other at 0.60-0.83 m
// without touching, that filter intervened and moved settle times by up to
// 9 s; the corners bind only within centimetres of contact.
//
// The rear. A camera that looks ahead never sees what is behind. What
// protects a robot's rear is the filter of the robot behind it, which sees it
// ahead and brakes or backs away when it reverses. Rear::Unseen is stricter:
// the QP is solved with v >= 0 first, and reversing allowed only where a
// barrier needs it (a robot coming at this one from ahead); the controller
// service does not use it (docs/safety.md: it made a revived leader's
// followers collide).

namespace visform::control {

namespace {

// Velocity estimate of a neighbour: finite differences of its sightings
// smoothed with this time constant [s] (vision jitters by centimetres per
// frame), and at most this fast [m/s].
constexpr double kVelocityTau = 0.3;
// A second estimate over about two frames: a robot ahead that stops dead
// reads as stopped within 0.1 s in it, while the smoothed one still has it
// driving on for 0.3 s. Each barrier takes whichever of the two closes in
// faster (the worse case for it): noise in the fast one can only make the
// filter brake early.
constexpr double kFastVelocityTau = 0.05;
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
    entries_[id] = {t, own.theta + theta, q, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), false};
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
  const double kf = e.has_velocity ? 1.0 - std::exp(-gap / kFastVelocityTau) : 1.0;
  e.fast_velocity += kf * (raw - e.fast_velocity);
  for (Eigen::Vector2d* x : {&e.velocity, &e.fast_velocity})
    if (x->norm() > kMaxNeighbourSpeed) *x *= kMaxNeighbourSpeed / x->norm();
  e.has_velocity = true;
  e.position = q;
  e.t_seen = t;
}

std::vector<Neighbour> NeighbourMemory::at(double t) { return at(t, std::nullopt); }

std::vector<Neighbour> NeighbourMemory::at(double t, const Eigen::Vector2d& own) {
  return at(t, std::optional<Eigen::Vector2d>(own));
}

std::vector<Neighbour> NeighbourMemory::at(double t, const std::optional<Eigen::Vector2d>& own) {
  std::vector<Neighbour> out;
  for (auto it = entries_.begin(); it != entries_.end();) {
    Entry& e = it->second;
    const double age = t - e.t_seen;
    const bool keep = own && e.velocity.norm() < kStandingSpeed &&
                      e.fast_velocity.norm() < kStandingSpeed &&
                      (e.position - *own).norm() < kKeepNear;
    if (age > memory_ + 1e-9 && keep) {
      // Standing, near, out of sight: it stays where it was seen (no drift).
      e.velocity = e.fast_velocity = Eigen::Vector2d::Zero();
    } else if (age > memory_ + 1e-9) {
      it = entries_.erase(it);
      continue;
    }
    const double ahead = std::max(0.0, age);
    Neighbour n;
    n.id = it->first;
    n.position = e.position + e.velocity * ahead;
    n.velocity = e.velocity;
    n.fast_velocity = e.fast_velocity;
    n.in_view = age <= 1e-9;
    n.heading = e.heading;
    out.push_back(n);
    ++it;
  }
  return out;
}

double pointBoxDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& c, double heading,
                        const Eigen::Vector2d& half, Eigen::Vector2d* normal) {
  const double cs = std::cos(heading), sn = std::sin(heading);
  const Eigen::Vector2d r = p - c;
  const Eigen::Vector2d l(cs * r.x() + sn * r.y(), -sn * r.x() + cs * r.y());  // box frame
  const Eigen::Vector2d out(std::max(0.0, std::abs(l.x()) - half.x()),
                            std::max(0.0, std::abs(l.y()) - half.y()));
  Eigen::Vector2d n_local;
  double dist;
  if (out.x() > 0.0 || out.y() > 0.0) {
    dist = out.norm();
    n_local = Eigen::Vector2d(std::copysign(out.x(), l.x()), std::copysign(out.y(), l.y())) / dist;
  } else {  // inside: the side it is nearest to
    const double px = half.x() - std::abs(l.x()), py = half.y() - std::abs(l.y());
    dist = -std::min(px, py);
    n_local = px <= py ? Eigen::Vector2d(std::copysign(1.0, l.x()), 0.0)
                      : Eigen::Vector2d(0.0, std::copysign(1.0, l.y()));
  }
  if (normal) *normal = Eigen::Vector2d(cs * n_local.x() - sn * n_local.y(),
                                        sn * n_local.x() + cs * n_local.y());
  return dist;
}

Eigen::Vector2d solveSafetyQp(const Eigen::Vector2d& nominal, double rho,
                              const std::vector<SafetyConstraint>& constraints) {
  // In x = (v, rho omega) the cost is |x − x0|² and each constraint a half
  // plane gᵀx >= b, g = (av, aw / rho). The QP's optimum lies in the interior
  // (x0), on one constraint's line (x0 projected onto it) or on two (their
  // intersection): checking every such point is exact for two unknowns, and
  // cheap for the few constraints near a robot (tens).
  struct Row {
    Eigen::Vector2d g;
    double b;
    bool hard;
  };
  std::vector<Row> rows;
  for (const SafetyConstraint& c : constraints) {
    const Eigen::Vector2d g(c.av, c.aw / rho);
    const double n = g.norm();
    if (n < kBesideCosine) continue;  // no command changes it (beside): left out
    rows.push_back({g / n, c.b / n, c.hard});
  }
  const Eigen::Vector2d x0(nominal.x(), rho * nominal.y());
  std::vector<Eigen::Vector2d> candidates{x0, Eigen::Vector2d::Zero(),
                                          Eigen::Vector2d(0.0, x0.y())};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    candidates.push_back(x0 + (rows[i].b - rows[i].g.dot(x0)) * rows[i].g);
    for (std::size_t j = i + 1; j < rows.size(); ++j) {
      const Eigen::Vector2d &gi = rows[i].g, &gj = rows[j].g;
      // Where the two miss by as much (the least larger miss of two that
      // exclude each other, e.g. robots ahead and behind): x0 projected onto
      // (gi − gj)ᵀx = bi − bj.
      const Eigen::Vector2d dg = gi - gj;
      if (dg.squaredNorm() > 1e-12)
        candidates.push_back(x0 + (rows[i].b - rows[j].b - dg.dot(x0)) / dg.squaredNorm() * dg);
      const double det = gi.x() * gj.y() - gi.y() * gj.x();
      if (std::abs(det) < 1e-9) continue;
      candidates.emplace_back((rows[i].b * gj.y() - rows[j].b * gi.y()) / det,
                              (gi.x() * rows[j].b - gj.x() * rows[i].b) / det);
    }
  }
  constexpr double kTol = 1e-9;
  std::optional<Eigen::Vector2d> best;
  double best_violation = 0.0, best_cost = 0.0;
  for (const Eigen::Vector2d& x : candidates) {
    double violation = 0.0;
    bool ok = true;
    for (const Row& r : rows) {
      const double miss = r.b - r.g.dot(x);
      if (r.hard && miss > kTol) ok = false;
      if (!r.hard) violation = std::max(violation, miss);
    }
    if (!ok) continue;
    violation = std::max(0.0, violation - kTol);
    const double cost = (x - x0).squaredNorm();
    if (!best || violation < best_violation - kTol ||
        (violation <= best_violation + kTol && cost < best_cost)) {
      best = x;
      best_violation = violation;
      best_cost = cost;
    }
  }
  if (!best) return nominal;  // hard constraints that exclude each other: not built by the filter
  return {best->x(), best->y() / rho};
}

SafetyFilter::SafetyFilter(const SafetyConfig& cfg, const RobotLimits& limits,
                           const Eigen::Vector2d& half_body, Rear rear)
    : cfg_(cfg), limits_(limits), half_body_(half_body), rear_(rear) {
  if (!(cfg.distance > 0.0) || !(cfg.gamma > 0.0) || !(cfg.memory >= 0.0))
    throw core::InputError("safety: distance and gamma must be > 0, memory >= 0");
}

std::vector<SafetyConstraint> SafetyFilter::constraints(
    const core::Pose2& own, const std::vector<Neighbour>& neighbours) const {
  std::vector<SafetyConstraint> out;
  const Eigen::Vector2d a = own.position();
  const Eigen::Vector2d e(std::cos(own.theta), std::sin(own.theta));
  const auto perp = [](const Eigen::Vector2d& x) { return Eigen::Vector2d(-x.y(), x.x()); };
  const auto corners = [](const Eigen::Vector2d& c, double heading, const Eigen::Vector2d& h) {
    const Eigen::Vector2d u(std::cos(heading), std::sin(heading)), s(-u.y(), u.x());
    return std::array<Eigen::Vector2d, 4>{c + h.x() * u + h.y() * s, c + h.x() * u - h.y() * s,
                                          c - h.x() * u + h.y() * s, c - h.x() * u - h.y() * s};
  };
  const double gc = kBodyGapGammaScale * cfg_.gamma;
  for (const Neighbour& n : neighbours) {
    const Eigen::Vector2d r = a - n.position;
    const double dist = r.norm();
    if (dist > kNeighbourRange || dist < 1e-9) continue;
    // The axles: h = |r| − D, h_dot = r̂ᵀ(v e − nu).
    const Eigen::Vector2d u = r / dist;
    // Of its two velocity estimates the one that closes in faster along m.
    const auto closing = [&](const Eigen::Vector2d& m) {
      return std::max(m.dot(n.velocity), m.dot(n.fast_velocity));
    };
    out.push_back(
        {u.dot(e), 0.0, closing(u) - cfg_.gamma * (dist - cfg_.distance - kDistanceMargin)});
    // The bodies: every own corner c against its box, h = dist(c, box) −
    // kBodyGap, c_dot = v e + omega J (c − a); and every corner p of its
    // box against the own box, whose nearest point b moves at v e + omega
    // J (b − a). The distance between two boxes is that of a corner of one of
    // them to the other, so these keep the bodies apart (its own turning is
    // unknown, and left out).
    for (const Eigen::Vector2d& c : corners(a, own.theta, half_body_)) {
      Eigen::Vector2d m;
      const double h = pointBoxDistance(c, n.position, n.heading, n.half_body, &m);
      if (h > kCornerRange) continue;
      out.push_back({m.dot(e), m.dot(perp(c - a)), closing(m) - gc * (h - kBodyGap)});
    }
    for (const Eigen::Vector2d& p : corners(n.position, n.heading, n.half_body)) {
      Eigen::Vector2d m;
      const double h = pointBoxDistance(p, a, own.theta, half_body_, &m);
      if (h > kCornerRange) continue;
      const Eigen::Vector2d b = p - h * m;
      out.push_back({-m.dot(e), -m.dot(perp(b - a)), closing(-m) - gc * (h - kBodyGap)});
    }
  }
  return out;
}

Eigen::Vector2d SafetyFilter::blindBand(const std::optional<BlindSpots>& blind) const {
  double lo = rear_ == Rear::Unseen ? 0.0 : -limits_.vmax, hi = limits_.vmax;
  if (!blind || cfg_.blind == SafetyConfig::Blind::Off) return {lo, hi};
  const double slow = std::min(cfg_.blind_speed, limits_.vmax);
  lo = std::max(lo, -slow);  // behind is never in the image
  if (blind->ahead && cfg_.blind == SafetyConfig::Blind::All) hi = slow;
  return {lo, hi};
}

SafetyOutcome SafetyFilter::filter(const Command& nominal, const core::Pose2& own, double v,
                                   double w, const std::vector<Neighbour>& neighbours, double dt,
                                   const std::optional<BlindSpots>& blind) const {
  SafetyOutcome out;
  out.command = nominal;
  if (!cfg_.enabled) return out;
  double nearest = std::numeric_limits<double>::infinity();
  for (const Neighbour& n : neighbours) {
    const double dist = (own.position() - n.position).norm();
    if (dist < nearest) {
      nearest = dist;
      out.closest = n.id;
    }
  }
  out.min_distance = out.closest ? nearest : 0.0;
  std::vector<SafetyConstraint> rows = constraints(own, neighbours);
  const Eigen::Vector2d band = blindBand(blind);
  if (rows.empty() && nominal.v >= band.x() && nominal.v <= band.y()) return out;
  const double wmax = limits_.wmax;
  const std::size_t barriers = rows.size();
  rows.push_back({-1.0, 0.0, -limits_.vmax, true});
  rows.push_back({1.0, 0.0, -limits_.vmax, true});
  rows.push_back({0.0, 1.0, -wmax, true});
  rows.push_back({0.0, -1.0, -wmax, true});
  const double rho = half_body_.norm();
  Eigen::Vector2d u = solveSafetyQp({nominal.v, nominal.w}, rho, rows);
  if (band.x() > -limits_.vmax || band.y() < limits_.vmax) {
    // Blind motion (Rear::Unseen: no reversing; BlindSpots: slow reversing,
    // slow ahead while the camera looks far off the heading)
    // within the band, unless the barriers cannot hold in it: a robot that
    // comes at this one is backed (or driven) away from as fast as that
    // needs, from the law's command brought into the band.
    std::vector<SafetyConstraint> in_band = rows;
    in_band.push_back({1.0, 0.0, band.x(), true});
    in_band.push_back({-1.0, 0.0, -band.y(), true});
    const Eigen::Vector2d ub = solveSafetyQp({nominal.v, nominal.w}, rho, in_band);
    bool holds = true;
    for (std::size_t i = 0; i < barriers; ++i)
      if (rows[i].av * ub.x() + rows[i].aw * ub.y() < rows[i].b - 1e-9) holds = false;
    u = holds ? ub
              : solveSafetyQp({std::clamp(nominal.v, band.x(), band.y()), nominal.w}, rho, rows);
  }
  if (std::abs(u.x() - nominal.v) <= kSafetyActiveTolerance &&
      rho * std::abs(u.y() - nominal.w) <= kSafetyActiveTolerance)
    return out;
  out.active = true;
  out.command.v = std::clamp(u.x(), -limits_.vmax, limits_.vmax);
  out.command.w = std::clamp(u.y(), -wmax, wmax);
  // The dynamic plant's force and torque that reach the filtered velocities
  // in one period (eq 2.1, m = J = 1), within their limits.
  out.command.F = std::clamp((out.command.v - v) / dt, -limits_.Fmax, limits_.Fmax);
  if (std::abs(out.command.w - nominal.w) > 1e-12)
    out.command.T = std::clamp((out.command.w - w) / dt, -limits_.Tmax, limits_.Tmax);
  return out;
}

}  // namespace visform::control
