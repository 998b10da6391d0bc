#pragma once
// Exact relative observations from true poses: what a perfect vision system
// would report (oracle measurement mode of the world).

#include "visform/core/se2.hpp"

namespace visform::world {

struct OracleObservation {
  int robot_id = 0;    // the robot seen (leader i)
  double ell = 0.0;    // eq 5.1: |p_i − c_k|, c_k = camera d ahead of k's axle
  double alpha = 0.0;  // eq 5.2: zeta_ik − theta_i
  double theta = 0.0;  // eq 5.3: theta_i − theta_k
  // Camera frame of §4.3.1 (x right, y down, z along the optical axis, which is
  // the follower's heading turned by the pan angle theta_p); y is 0 (planar).
  double xc = 0.0, yc = 0.0, zc = 0.0;
  double theta_t = 0.0;  // eq 4.2: atan(−xc / zc), bearing of i in the camera
  double theta_m = 0.0;  // eq 4.3: theta_t − alpha
};

// Observation of `leader` (id `leader_id`) by `follower` whose camera sits d
// ahead of its axle on a pan joint at angle `pan`.
OracleObservation oracleObservation(int leader_id, const core::Pose2& leader,
                                    const core::Pose2& follower, double d, double pan);

}  // namespace visform::world
