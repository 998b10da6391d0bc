#include "visform/world/oracle.hpp"

#include <cmath>

#include "visform/core/angles.hpp"
#include "visform/model/polar_state.hpp"

namespace visform::world {

OracleObservation oracleObservation(int leader_id, const core::Pose2& leader,
                                    const core::Pose2& follower, double d, double pan) {
  const model::LeaderFollowerState x = model::leaderFollowerState(leader, follower, d);
  const Eigen::Vector2d diff = leader.position() - follower.ahead(d);  // camera of §2.1 to leader
  OracleObservation o;
  o.robot_id = leader_id;
  o.ell = x.ell;                             // eq 5.1
  o.alpha = x.alpha;                         // eq 5.2
  o.theta = x.theta;                         // eq 5.3
  const double axis = follower.theta + pan;  // optical axis in the world
  const double forward = std::cos(axis) * diff.x() + std::sin(axis) * diff.y();
  const double left = -std::sin(axis) * diff.x() + std::cos(axis) * diff.y();
  o.zc = forward;
  o.xc = -left;
  o.yc = 0.0;
  o.theta_t = std::atan2(-o.xc, o.zc);  // eq 4.2 (atan2: also behind the camera)
  o.theta_m = core::wrapAngle(o.theta_t - o.alpha);
  return o;
}

}  // namespace visform::world
