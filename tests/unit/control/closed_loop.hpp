#pragma once
// A small closed loop for the control tests: leaders driven along a reference
// (line or circle) by a velocity loop, followers integrated as the dynamic
// unicycle (eq 2.1) with RK4 sub-steps, samples computed from true poses.

#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "visform/control/follower.hpp"
#include "visform/model/first_order.hpp"
#include "visform/model/polar_state.hpp"
#include "visform/model/unicycle.hpp"

namespace visform::control::testing {

struct LoopSetup {
  LawConfig law;
  RobotLimits self;
  FollowerSpec spec;
  model::UnicycleState follower{-2, -1, 0, 0.01, 0};
  std::array<model::UnicycleState, 2> leaders{model::UnicycleState{0, 0, 0, 0.01, 0},
                                              model::UnicycleState{0, 0, 0, 0.01, 0}};
  Eigen::Vector2d leader_ref{1.0, 0.0};  // leader (v, w): line (1, 0) or circle (1, 0.3)
  double dt = 0.01;                      // control period
  int substeps = 10;                     // plant RK4 steps per control period
  int camera_every = 1;                  // a fresh measurement every n control periods
  bool ideal_extras = true;              // fill rates / leader_u / leader_du
  double duration = 15.0;
  // Leader 0 invisible in [lost_from, lost_to).
  double lost_from = -1.0, lost_to = -1.0;
};

struct LoopTrace {
  std::vector<double> t;
  std::vector<Eigen::Vector2d> e;      // errors() after each step
  std::vector<Eigen::Vector2d> e_true; // errors from true poses
  std::vector<Command> cmd;
  std::vector<model::UnicycleState> follower;
  double max_abs_v = 0.0;
  bool all_finite = true;

  // First time after which |e_true| < tol componentwise to the end (or +inf).
  double settleTime(double tol) const {
    double ts = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (std::abs(e_true[i](0)) >= tol || std::abs(e_true[i](1)) >= tol) ts = t[i] + 1e-9;
    }
    return ts >= t.back() ? INFINITY : ts;
  }
  // RMS of each error component over [from, end].
  Eigen::Vector2d rms(double from) const {
    Eigen::Vector2d s = Eigen::Vector2d::Zero();
    int n = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t[i] < from) continue;
      s += e_true[i].cwiseAbs2();
      ++n;
    }
    return (s / std::max(n, 1)).cwiseSqrt();
  }
  // Max |F| and |T| over [from, to).
  Eigen::Vector2d peakEffort(double from, double to) const {
    Eigen::Vector2d p = Eigen::Vector2d::Zero();
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t[i] < from || t[i] >= to) continue;
      p = p.cwiseMax(Eigen::Vector2d(std::abs(cmd[i].F), std::abs(cmd[i].T)));
    }
    return p;
  }
};

LoopTrace runLoop(const LoopSetup& setup);

}  // namespace visform::control::testing
