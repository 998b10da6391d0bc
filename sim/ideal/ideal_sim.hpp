#pragma once
// The ideal-sensing formation simulator: every robot's dynamic unicycle (eq 2.1)
// integrated with RK4, the control laws sampled at the scenario's period, and
// relative measurements computed exactly (or with the noise of §4.5) from the
// true poses. No vision, no processes: the reference the swarm is measured against.

#include <functional>

#include "visform/metrics/run_files.hpp"
#include "visform/metrics/run_log.hpp"
#include "visform/scenario/scenario.hpp"

namespace visform::sim {

struct IdealRun {
  metrics::TrajectoryLog trajectory;  // one row per control period
  metrics::ErrorLog errors;
  std::vector<metrics::RunEvent> events;  // law status changes (kind "status": "leader lost", ...)
};

struct IdealOptions {
  // Feed held measurements to the laws as if they were new ones (a naive
  // zero-order hold). Only for showing why the HGO must be a sampled-data
  // observer: with it, a small epsilon re-converges to each held sample and
  // estimates rates of about zero.
  bool hold_as_fresh = false;
  // 0: every robot's drive applies the force and torque its law asks for (eq
  // 2.1). > 0: it tracks the commanded velocities as the world's drive does,
  // F = k (v_cmd − v), T = k (w_cmd − w) every sub-step [1/s]; the laws' model
  // of their own acceleration is then off by the drive's lag.
  double drive_gain = 0.0;
  std::function<void(double)> progress;  // called about every simulated second
};

IdealRun runIdeal(const scenario::Scenario& sc, const IdealOptions& options = {});

}  // namespace visform::sim
