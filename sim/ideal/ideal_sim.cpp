#include "ideal_sim.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>

#include "visform/control/follower.hpp"
#include "visform/control/leader.hpp"
#include "visform/control/safety_filter.hpp"
#include "visform/core/angles.hpp"
#include "visform/core/rng.hpp"
#include "visform/model/first_order.hpp"
#include "visform/model/polar_state.hpp"
#include "visform/model/unicycle.hpp"

namespace visform::sim {

namespace {

struct Robot {
  const scenario::RobotConfig* cfg = nullptr;
  model::UnicycleState state;
  std::unique_ptr<control::LeaderController> leader;
  std::unique_ptr<control::FollowerController> follower;
  control::Command cmd;
  control::FollowerSample held;  // last measurement (zero-order hold between samples)
  core::Rng rng{0};
  control::CommandStatus status = control::CommandStatus::Ok;
  std::optional<control::SafetyFilter> safety;  // followers, unless safety.enabled is false
  bool safety_active = false;
};

// Ideal sensing for the safety filter: every other robot, exact (no field of view).
std::vector<control::Neighbour> neighboursOf(int self, const std::map<int, Robot>& robots) {
  std::vector<control::Neighbour> out;
  for (const auto& [id, r] : robots) {
    if (id == self) continue;
    const auto& s = r.state;
    control::Neighbour n;
    n.id = id;
    n.position = {s.x, s.y};
    n.velocity = s.v * Eigen::Vector2d(std::cos(s.theta), std::sin(s.theta));
    n.fast_velocity = n.velocity;
    n.heading = s.theta;
    n.half_body = 0.5 * Eigen::Vector2d(r.cfg->body.length, r.cfg->body.width);
    out.push_back(n);
  }
  return out;
}

model::SpeedLimits speedLimits(const control::RobotLimits& l) { return {l.vmax, l.wmax}; }

// Exact view of leader `l` from follower `k`, with the §4.5 measurement noise if enabled.
control::LeaderView view(const Robot& l, const Robot& k, const scenario::MeasurementConfig& m,
                         core::Rng& rng) {
  const double d = k.cfg->limits.d;
  const auto x = model::leaderFollowerState(l.state.pose(), k.state.pose(), d);
  control::LeaderView v;
  v.valid = true;
  v.ell = x.ell;
  v.alpha = x.alpha;
  v.theta = x.theta;
  const Eigen::Vector2d uk(k.state.v, k.state.w), ui(l.state.v, l.state.w);
  const auto r = model::polarRates(x, uk, ui, d);
  v.rates = Eigen::Vector2d(r.ell_dot, r.alpha_dot);
  v.leader_u = ui;
  // The leader's acceleration this period: its (saturated) command, already computed
  // because robots are stepped leaders first (topological order).
  const bool v_at_limit = std::abs(l.state.v) >= l.cfg->limits.vmax && l.cmd.F * l.state.v > 0;
  const bool w_at_limit = std::abs(l.state.w) >= l.cfg->limits.wmax && l.cmd.T * l.state.w > 0;
  v.leader_du = Eigen::Vector2d(v_at_limit ? 0.0 : l.cmd.F, w_at_limit ? 0.0 : l.cmd.T);
  if (m.noise) {
    v.ell += m.bias[0] + rng.normal(0.0, std::sqrt(m.covariance[0]));
    v.alpha = core::wrapAngle(v.alpha + m.bias[1] + rng.normal(0.0, std::sqrt(m.covariance[1])));
    v.theta = core::wrapAngle(v.theta + m.bias[2] + rng.normal(0.0, std::sqrt(m.covariance[2])));
  }
  return v;
}

}  // namespace

IdealRun runIdeal(const scenario::Scenario& sc, const IdealOptions& options) {
  const auto& progress = options.progress;
  const auto order = sc.graph.topologicalOrder();
  std::map<int, Robot> robots;
  core::Rng base(sc.seed);
  for (const auto& cfg : sc.robots) {
    Robot r;
    r.cfg = &cfg;
    r.state = {cfg.pose.x, cfg.pose.y, cfg.pose.theta, cfg.speed, 0.0};
    r.rng = base.fork(static_cast<std::uint64_t>(cfg.id));
    if (cfg.trajectory) r.leader = std::make_unique<control::LeaderController>(*cfg.trajectory, cfg.limits);
    else r.follower = control::makeFollowerController(cfg.law, cfg.limits, scenario::followerSpec(*cfg.follow));
    if (sc.safety.enabled && (r.follower || sc.safety.leaders)) r.safety.emplace(sc.safety, cfg.limits,
                      0.5 * Eigen::Vector2d(cfg.body.length, cfg.body.width));
    robots.emplace(cfg.id, std::move(r));
  }

  IdealRun run;
  for (const auto& cfg : sc.robots) run.trajectory.ids.push_back(cfg.id);
  auto record = [&](double t) {
    std::vector<metrics::RobotSample> row;
    for (int id : run.trajectory.ids) {
      const auto& s = robots.at(id).state;
      row.push_back({s.x, s.y, s.theta, s.v, s.w, true});
    }
    run.trajectory.append(t, std::move(row));
  };

  // Continuous measurement (the thesis' setting): the laws run, and measure, at
  // every integration sub-step. Otherwise they run every dt and the measurement
  // is refreshed every measurement_period (held in between).
  const bool continuous = sc.time.continuous();
  const int substeps = sc.time.substeps;
  const double h_ctrl = continuous ? sc.time.dt / substeps : sc.time.dt;
  const int inner = continuous ? 1 : substeps;
  const long ticks_per_dt = continuous ? substeps : 1;
  const long meas_every =
      continuous ? 1 : std::max(1L, std::lround(sc.time.measurement_period / sc.time.dt));
  const long n_ticks = std::lround(sc.time.duration / h_ctrl);

  record(0.0);
  double next_progress = 1.0;
  for (long n = 0; n < n_ticks; ++n) {
    const double t = n * h_ctrl;
    const bool fresh = n % meas_every == 0;
    for (int id : order) {
      Robot& r = robots.at(id);
      if (r.leader) {
        r.cmd = r.leader->step(t, r.state.pose(), r.state.v, r.state.w, h_ctrl);
      } else {
        control::FollowerSample smp;
        if (fresh) {
          const auto& leaders = r.cfg->follow->leaders;
          for (std::size_t i = 0; i < leaders.size(); ++i) {
            auto& lv = smp.leaders[i];
            lv = view(robots.at(leaders[i]), r, sc.measurement, r.rng);
            // Each law gets exactly its information level (§5.3): PSFB everything,
            // RSFB the rates, OFB only the measured (ell, alpha, theta).
            if (r.cfg->law.kind != control::LawKind::Psfb) lv.leader_u.reset(), lv.leader_du.reset();
            if (r.cfg->law.kind == control::LawKind::Ofb) lv.rates.reset();
          }
          r.held = smp;
        } else {
          smp = r.held;
        }
        smp.t = t;
        smp.fresh = fresh || options.hold_as_fresh;
        smp.v = r.state.v;
        smp.w = r.state.w;
        r.cmd = r.follower->step(smp, h_ctrl);
      }
      if (r.safety) {
        const auto out = r.safety->filter(r.cmd, r.state.pose(), r.state.v, r.state.w,
                                          neighboursOf(id, robots), h_ctrl);
        r.cmd = out.command;
        if (out.active != r.safety_active) {
          std::vector<int> who{id};
          if (out.closest) who.push_back(*out.closest);
          char detail[80];
          std::snprintf(detail, sizeof detail, "closest robot%d at %.3f m", out.closest.value_or(-1),
                        out.min_distance);
          run.events.push_back({t, out.active ? "safety_start" : "safety_end", who, detail});
          r.safety_active = out.active;
        }
      }
      if (r.cmd.status != r.status) {
        run.events.push_back({t, "status", {id}, control::toString(r.cmd.status)});
        r.status = r.cmd.status;
      }
    }
    for (auto& [id, r] : robots) {
      const auto& lim = r.cfg->limits;
      const double F = std::clamp(r.cmd.F, -lim.Fmax, lim.Fmax);
      const double T = std::clamp(r.cmd.T, -lim.Tmax, lim.Tmax);
      const double k = options.drive_gain;
      for (int s = 0; s < inner; ++s) {
        // The world's drive tracks the velocity command (F = m k (v_cmd − v), m = J = 1).
        const double Fs = k > 0 ? std::clamp(k * (r.cmd.v - r.state.v), -lim.Fmax, lim.Fmax) : F;
        const double Ts = k > 0 ? std::clamp(k * (r.cmd.w - r.state.w), -lim.Tmax, lim.Tmax) : T;
        r.state = model::rk4Step(r.state, Fs, Ts, h_ctrl / inner, speedLimits(lim));
      }
    }
    if ((n + 1) % ticks_per_dt == 0) record((n + 1) * h_ctrl);
    if (progress && t + h_ctrl >= next_progress) {
      progress(t + h_ctrl);
      next_progress += 1.0;
    }
  }
  run.errors = metrics::computeErrors(sc, run.trajectory);
  return run;
}

}  // namespace visform::sim
