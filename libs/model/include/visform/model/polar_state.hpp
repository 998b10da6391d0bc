#pragma once
// Leader–follower polar coordinates (eq 2.2–2.4, 5.1–5.4) and the two-leader
// state (eq 5.18, delta_k of eq 5.20), computed from poses.

#include "visform/core/se2.hpp"

namespace visform::model {

// Relative state of follower k to leader i; the follower's camera sits d ahead
// of its axle: c = (x_k + d cos th_k, y_k + d sin th_k).
struct LeaderFollowerState {
  double ell = 0.0;    // eq 5.1: |p_i − c|
  double alpha = 0.0;  // eq 5.2: zeta − theta_i
  double theta = 0.0;  // eq 5.3: theta_i − theta_k
  double beta = 0.0;   // eq 5.4: zeta − theta_k = alpha + theta
  double zeta = 0.0;   // atan2(y_i − y_c, x_i − x_c), world frame
};

LeaderFollowerState leaderFollowerState(const core::Pose2& leader, const core::Pose2& follower,
                                        double d);

// Builds the state from the three measured quantities (ell, alpha, theta); zeta
// is not observable from them and is left 0.
LeaderFollowerState fromMeasurement(double ell, double alpha, double theta);

// eq 5.18: follower k with leaders i and j.
struct TwoLeaderState {
  LeaderFollowerState ik;
  LeaderFollowerState jk;
  double delta = 0.0;  // eq 5.20: zeta_jk − zeta_ik = beta_jk − beta_ik, wrapped
};

TwoLeaderState twoLeaderState(const core::Pose2& leader_i, const core::Pose2& leader_j,
                              const core::Pose2& follower, double d);
TwoLeaderState twoLeaderState(const LeaderFollowerState& ik, const LeaderFollowerState& jk);

}  // namespace visform::model
