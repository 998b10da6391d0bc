#include "visform/scenario/feasibility.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>

#include "visform/control/leader.hpp"
#include "visform/core/angles.hpp"
#include "visform/formation/shape.hpp"
#include "visform/model/unicycle.hpp"

namespace visform::scenario {

namespace {

Eigen::Vector2d heading(double th) { return {std::cos(th), std::sin(th)}; }
Eigen::Vector2d perp(const Eigen::Vector2d& u) { return {-u.y(), u.x()}; }  // J u

// A robot's demanded state at one instant.
struct Place {
  Eigen::Vector2d axle = Eigen::Vector2d::Zero();
  double theta = 0.0;
  double v = 0.0, w = 0.0;
  bool placed = false;
};

// The two intersections of |pi − c| = a and |pj − c| = b (none if the circles miss).
std::vector<Eigen::Vector2d> twoCircles(const Eigen::Vector2d& pi, const Eigen::Vector2d& pj,
                                        double a, double b) {
  const Eigen::Vector2d u = pj - pi;
  const double D = u.norm();
  if (D < 1e-9 || D > a + b || D < std::abs(a - b)) return {};
  const double along = (a * a - b * b + D * D) / (2.0 * D);
  const double h = std::sqrt(std::max(0.0, a * a - along * along));
  const Eigen::Vector2d e = u / D;
  return {pi + along * e + h * perp(e), pi + along * e - h * perp(e)};
}

// The place of a robot whose camera point is c, in the rigid motion (v, w)
// about `centre` (w != 0) or the translation at v along `dir_theta` (w = 0).
// Of the two headings (forward or backing up) the one nearer `hint`.
Place placeFromCamera(const Eigen::Vector2d& c, double d, double v, double w,
                      const Eigen::Vector2d& centre, double dir_theta, double hint) {
  Place p;
  p.placed = true;
  p.w = w;
  if (std::abs(w) < 1e-12) {
    p.theta = dir_theta;
    p.v = v;
    p.axle = c - d * heading(dir_theta);
    return p;
  }
  const Eigen::Vector2d q = c - centre;
  const double r2 = q.squaredNorm() - d * d;
  if (r2 <= 0.0) {  // the camera within d of the centre: turning in place about it
    p.theta = hint;
    p.v = 0.0;
    p.axle = c - d * heading(hint);
    return p;
  }
  const double Ra = std::sqrt(r2);
  const double s = w > 0 ? 1.0 : -1.0;
  std::optional<Place> best;
  for (double sigma : {1.0, -1.0}) {  // heading along (+1) or against (−1) the motion
    // h = sigma s J (a − C) / Ra and c = a + d h  =>  a − C = (q − k J q) / (1 + k^2), k = sigma s d / Ra.
    const double k = sigma * s * d / Ra;
    const Eigen::Vector2d rel = (q - k * perp(q)) / (1.0 + k * k);
    const Eigen::Vector2d h = sigma * s * perp(rel) / Ra;
    Place cand = p;
    cand.axle = centre + rel;
    cand.theta = std::atan2(h.y(), h.x());
    cand.v = sigma * std::abs(w) * Ra;
    if (!best || std::abs(core::angleDiff(cand.theta, hint)) < std::abs(core::angleDiff(best->theta, hint)))
      best = cand;
  }
  return *best;
}

std::string fmt(const char* f, double a) {
  char b[64];
  std::snprintf(b, sizeof b, f, a);
  return b;
}

std::string point(const Eigen::Vector2d& p) {
  char b[64];
  std::snprintf(b, sizeof b, "(%.3g, %.3g)", std::abs(p.x()) < 5e-4 ? 0.0 : p.x(),
                std::abs(p.y()) < 5e-4 ? 0.0 : p.y());
  return b;
}

}  // namespace

Feasibility checkFeasibility(const Scenario& sc) {
  Feasibility out;
  const auto order = sc.graph.topologicalOrder();
  std::map<int, double> offsets;
  for (const auto& r : sc.robots) offsets[r.id] = r.limits.d;
  const auto shape = formation::designedShape(sc.graph, offsets);

  // The formation leaders, simulated as visform-sim runs them.
  struct LeaderRun {
    std::unique_ptr<control::LeaderController> ctrl;
    model::UnicycleState state;
  };
  std::map<int, LeaderRun> leaders;
  for (const auto& r : sc.robots) {
    if (!r.trajectory) continue;
    LeaderRun lr;
    lr.ctrl = std::make_unique<control::LeaderController>(*r.trajectory, r.limits);
    lr.state = {r.pose.x, r.pose.y, r.pose.theta, r.speed, 0.0};
    leaders.emplace(r.id, std::move(lr));
  }

  struct Worst {
    double ratio = -1.0;
    Violation v;
  };
  std::map<int, Worst> worst_v, worst_w;
  std::map<int, RobotDemand> demand;
  std::map<int, Eigen::Vector2d> last_camera;  // 2lf: the side, by continuity
  for (const auto& r : sc.robots) {
    RobotDemand& d = demand[r.id];
    d.robot = r.id;
    d.vmax = r.limits.vmax;
    d.wbound = r.isLeader() ? r.limits.wmax : std::min(r.limits.wmax, r.law.omega_max);
  }

  const double dt = sc.time.dt;
  const long n_ticks = std::lround(sc.time.duration / dt);
  for (long n = 0; n <= n_ticks; ++n) {
    const double t = n * dt;
    std::map<int, Place> place;
    std::map<int, int> root_of;
    for (int id : order) {
      const RobotConfig& r = sc.robot(id);
      if (r.trajectory) {
        auto& lr = leaders.at(id);
        Place p;
        p.placed = true;
        p.axle = {lr.state.x, lr.state.y};
        p.theta = lr.state.theta;
        p.v = lr.state.v;
        p.w = lr.state.w;
        place[id] = p;
        root_of[id] = id;
        continue;
      }
      const auto& spec = *r.follow;
      const Place& li = place[spec.leaders[0]];
      if (!li.placed) continue;
      const int root = root_of.at(spec.leaders[0]);
      const Place& rp = place[root];
      const Eigen::Vector2d centre =
          std::abs(rp.w) > 1e-12 ? Eigen::Vector2d(rp.axle + (rp.v / rp.w) * perp(heading(rp.theta)))
                                 : Eigen::Vector2d::Zero();
      std::optional<Eigen::Vector2d> c;
      if (spec.leaders.size() == 1) {
        c = li.axle - spec.ell * heading(li.theta + spec.second);
      } else {
        const Place& lj = place[spec.leaders[1]];
        if (!lj.placed) continue;
        const auto cs = twoCircles(li.axle, lj.axle, spec.ell, spec.second);
        if (cs.empty()) continue;  // no place now: the run shows what happens
        Eigen::Vector2d ref;
        if (auto it = last_camera.find(id); it != last_camera.end()) {
          ref = it->second;
        } else if (auto s = shape.find(id); s != shape.end() && shape.count(root)) {
          // The designed camera point, in the world as the root stands now.
          const Eigen::Vector2d local = s->second.axle + Eigen::Vector2d(r.limits.d, 0.0);
          const double th = rp.theta;
          ref = rp.axle + Eigen::Vector2d(std::cos(th) * local.x() - std::sin(th) * local.y(),
                                          std::sin(th) * local.x() + std::cos(th) * local.y());
        } else {
          ref = cs[0];
        }
        c = (cs[0] - ref).norm() <= (cs[1] - ref).norm() ? cs[0] : cs[1];
        last_camera[id] = *c;
      }
      Place p = placeFromCamera(*c, r.limits.d, rp.v, rp.w, centre, rp.theta, li.theta);
      place[id] = p;
      root_of[id] = root;
    }

    for (int id : order) {
      const Place& p = place[id];
      if (!p.placed) continue;
      const RobotConfig& r = sc.robot(id);
      RobotDemand& d = demand[id];
      d.max_v = std::max(d.max_v, std::abs(p.v));
      d.max_w = std::max(d.max_w, std::abs(p.w));
      // Where: a corner of the root's waypoints, its circle, or the time.
      const RobotConfig& root = sc.robot(root_of.at(id));
      const Place& rp = place[root.id];
      auto where = [&]() -> std::string {
        const double radius = std::abs(p.w) > 1e-12 ? std::abs(p.v / p.w) : INFINITY;
        switch (root.trajectory->kind) {
          case control::TrajectoryKind::Waypoints: {
            const auto& wps = root.trajectory->waypoints;
            std::size_t best = 0;
            for (std::size_t k = 1; k < wps.size(); ++k) {
              const Eigen::Vector2d a(wps[k][0], wps[k][1]), b(wps[best][0], wps[best][1]);
              if ((a - rp.axle).norm() < (b - rp.axle).norm()) best = k;
            }
            return "at the corner near " + point({wps[best][0], wps[best][1]});
          }
          case control::TrajectoryKind::Circle:
            return std::isfinite(radius) ? "on its circle of radius " + fmt("%.2f", radius) + " m"
                                         : "on the line";
          case control::TrajectoryKind::Line:
            return "on the line";
          case control::TrajectoryKind::Profile:
            return "at t = " + fmt("%.1f", t) + " s near " + point(p.axle) +
                   (std::isfinite(radius) ? ", turning on radius " + fmt("%.2f", radius) + " m" : "");
        }
        return "";
      };
      auto consider = [&](std::map<int, Worst>& worst, DemandKind kind, double need, double limit,
                          const std::string& limit_name) {
        if (!(need > limit + 1e-9)) return;
        const double ratio = need / limit;
        Worst& w = worst[id];
        if (ratio <= w.ratio) return;
        w.ratio = ratio;
        w.v = {id, kind, need, limit, t, p.axle, where(), limit_name};
      };
      consider(worst_v, DemandKind::Speed, std::abs(p.v), r.limits.vmax, "vmax");
      const bool law_bound = !r.isLeader() && r.law.omega_max < r.limits.wmax;
      consider(worst_w, DemandKind::TurnRate, std::abs(p.w), d.wbound,
               law_bound ? "law.omega_max" : "wmax");
    }

    // The leaders' next period, as visform-sim steps them.
    for (auto& [id, lr] : leaders) {
      const RobotConfig& r = sc.robot(id);
      const control::Command cmd = lr.ctrl->step(t, lr.state.pose(), lr.state.v, lr.state.w, dt);
      const double F = std::clamp(cmd.F, -r.limits.Fmax, r.limits.Fmax);
      const double T = std::clamp(cmd.T, -r.limits.Tmax, r.limits.Tmax);
      for (int s = 0; s < sc.time.substeps; ++s)
        lr.state = model::rk4Step(lr.state, F, T, dt / sc.time.substeps, {r.limits.vmax, r.limits.wmax});
    }
  }

  for (int id : order) out.robots.push_back(demand[id]);
  for (int id : order) {
    if (auto it = worst_v.find(id); it != worst_v.end()) out.violations.push_back(it->second.v);
    if (auto it = worst_w.find(id); it != worst_w.end()) out.violations.push_back(it->second.v);
  }
  return out;
}

std::string message(const Violation& v) {
  char b[256];
  if (v.kind == DemandKind::Speed) {
    std::snprintf(b, sizeof b, "robot %d needs %.2f m/s %s; vmax %g", v.robot, v.need, v.where.c_str(),
                  v.limit);
  } else {
    std::snprintf(b, sizeof b, "robot %d needs %.2f rad/s %s; %s %g", v.robot, v.need, v.where.c_str(),
                  v.limit_name == "law.omega_max" ? "turn bound (law.omega_max)" : "wmax", v.limit);
  }
  return b;
}

}  // namespace visform::scenario
