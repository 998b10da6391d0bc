#include "visform/model/polar_state.hpp"

#include <cmath>

#include "visform/core/angles.hpp"

namespace visform::model {

using core::wrapAngle;

LeaderFollowerState leaderFollowerState(const core::Pose2& leader, const core::Pose2& follower,
                                        double d) {
  const Eigen::Vector2d r = leader.position() - follower.ahead(d);
  LeaderFollowerState s;
  s.ell = r.norm();                                  // eq 5.1
  s.zeta = std::atan2(r.y(), r.x());
  s.alpha = wrapAngle(s.zeta - leader.theta);        // eq 5.2
  s.theta = wrapAngle(leader.theta - follower.theta);  // eq 5.3
  s.beta = wrapAngle(s.zeta - follower.theta);       // eq 5.4
  return s;
}

LeaderFollowerState fromMeasurement(double ell, double alpha, double theta) {
  LeaderFollowerState s;
  s.ell = ell;
  s.alpha = wrapAngle(alpha);
  s.theta = wrapAngle(theta);
  s.beta = wrapAngle(alpha + theta);
  return s;
}

TwoLeaderState twoLeaderState(const LeaderFollowerState& ik, const LeaderFollowerState& jk) {
  return {ik, jk, wrapAngle(jk.beta - ik.beta)};
}

TwoLeaderState twoLeaderState(const core::Pose2& leader_i, const core::Pose2& leader_j,
                              const core::Pose2& follower, double d) {
  return twoLeaderState(leaderFollowerState(leader_i, follower, d),
                        leaderFollowerState(leader_j, follower, d));
}

}  // namespace visform::model
