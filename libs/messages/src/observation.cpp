#include "visform/messages/observation.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace visform::messages {

visform::msg::RobotObservation toMessage(int robot, const vision::FormationVariables& vars) {
  visform::msg::RobotObservation r;
  r.robot_id(static_cast<std::uint32_t>(robot));
  r.ell(vars.ell);
  r.alpha(vars.alpha);
  r.theta(vars.theta);
  r.theta_t(vars.theta_t);
  r.theta_m(vars.theta_m);
  r.xc(vars.pc.x());
  r.yc(vars.pc.y());
  r.zc(vars.pc.z());
  r.covariance(std::array<double, 9>{});
  r.reprojection_error(0.0);
  return r;
}

visform::msg::RobotObservation toMessage(const vision::RobotObservation& seen) {
  visform::msg::RobotObservation r = toMessage(seen.robot, seen.vars);
  std::array<double, 9> cov{};
  for (int i = 0; i < 9; ++i) cov[static_cast<std::size_t>(i)] = seen.covariance(i / 3, i % 3);
  r.covariance(cov);
  std::vector<std::uint32_t> faces;
  for (int f : seen.faces)
    if (faces.size() < 8) faces.push_back(static_cast<std::uint32_t>(f));
  r.faces(faces);
  r.reprojection_error(seen.reproj_rms);
  return r;
}

}  // namespace visform::messages
