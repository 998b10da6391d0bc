#include "closed_loop.hpp"

#include <algorithm>

#include "visform/core/angles.hpp"

namespace visform::control::testing {

namespace {

Eigen::Vector2d trueErrors(const LoopSetup& s, const std::array<model::UnicycleState, 2>& leaders,
                           const model::UnicycleState& f) {
  const auto xi = model::leaderFollowerState(leaders[0].pose(), f.pose(), s.self.d);
  if (s.spec.mode_leaders == 1) {
    return {s.spec.ell_d - xi.ell, core::angleDiff(s.spec.second_d, xi.alpha)};
  }
  const auto xj = model::leaderFollowerState(leaders[1].pose(), f.pose(), s.self.d);
  return {s.spec.ell_d - xi.ell, s.spec.second_d - xj.ell};
}

}  // namespace

LoopTrace runLoop(const LoopSetup& s) {
  auto ctrl = makeFollowerController(s.law, s.self, s.spec);
  const model::SpeedLimits flim{s.self.vmax, s.self.wmax};
  const model::SpeedLimits llim{2.0, 3.0};
  auto leaders = s.leaders;
  auto f = s.follower;
  FollowerSample held;
  LoopTrace tr;
  const int steps = static_cast<int>(std::lround(s.duration / s.dt));
  const int nl = s.spec.mode_leaders;
  for (int k = 0; k < steps; ++k) {
    const double t = k * s.dt;
    // Leader velocity loop towards the reference (as a leader law would).
    std::array<Eigen::Vector2d, 2> lacc;
    for (int i = 0; i < 2; ++i) {
      lacc[i] = Eigen::Vector2d(std::clamp(10.0 * (s.leader_ref(0) - leaders[i].v), -10.0, 10.0),
                                std::clamp(10.0 * (s.leader_ref(1) - leaders[i].w), -20.0, 20.0));
    }
    FollowerSample smp;
    smp.t = t;
    smp.v = f.v;
    smp.w = f.w;
    const bool fresh = k % s.camera_every == 0;
    smp.fresh = fresh;
    for (int i = 0; i < nl; ++i) {
      LeaderView& lv = smp.leaders[i];
      if (fresh) {
        const auto x = model::leaderFollowerState(leaders[i].pose(), f.pose(), s.self.d);
        lv.valid = !(i == 0 && t >= s.lost_from && t < s.lost_to);
        lv.ell = x.ell;
        lv.alpha = x.alpha;
        lv.theta = x.theta;
        if (s.ideal_extras) {
          const Eigen::Vector2d ui(leaders[i].v, leaders[i].w), uk(f.v, f.w);
          const auto r = model::polarRates(x, uk, ui, s.self.d);
          lv.rates = Eigen::Vector2d(r.ell_dot, r.alpha_dot);
          lv.leader_u = ui;
          lv.leader_du = lacc[i];
        }
      } else {
        lv = held.leaders[i];  // held sample
        lv.valid = lv.valid && !(i == 0 && t >= s.lost_from && t < s.lost_to);
      }
    }
    if (fresh) held = smp;
    const Command c = ctrl->step(smp, s.dt);
    tr.all_finite = tr.all_finite && std::isfinite(c.v) && std::isfinite(c.w) &&
                    std::isfinite(c.F) && std::isfinite(c.T) && ctrl->errors().allFinite();
    const double h = s.dt / s.substeps;
    for (int j = 0; j < s.substeps; ++j) {
      f = model::rk4Step(f, c.F, c.T, h, flim);
      for (int i = 0; i < 2; ++i) leaders[i] = model::rk4Step(leaders[i], lacc[i](0), lacc[i](1), h, llim);
    }
    tr.t.push_back(t + s.dt);
    tr.e.push_back(ctrl->errors());
    tr.e_true.push_back(trueErrors(s, leaders, f));
    tr.cmd.push_back(c);
    tr.follower.push_back(f);
    tr.max_abs_v = std::max(tr.max_abs_v, std::abs(f.v));
  }
  return tr;
}

}  // namespace visform::control::testing
