#include "visform/control/follower.hpp"

#include "spec_follower.hpp"

namespace visform::control {

std::unique_ptr<FollowerController> makeFollowerController(const LawConfig& cfg,
                                                           const RobotLimits& self,
                                                           const FollowerSpec& spec) {
  return std::make_unique<SpecFollower>(cfg, self, spec);
}

}  // namespace visform::control
