#include "visform/control/follower.hpp"

#include "spec_follower.hpp"

namespace visform::control {

std::string toString(CommandStatus status) {
  switch (status) {
    case CommandStatus::Ok: return "ok";
    case CommandStatus::LeaderLost: return "leader lost";
    case CommandStatus::CollisionGuard: return "ell below ell_min (collision guard)";
    case CommandStatus::TwoLeaderSingular: return "two-leader singular: sin(delta) ~ 0 (Remark 5.1.5)";
    case CommandStatus::BelowVmin: return "v below vmin (Remark 5.1.4): accelerating";
    case CommandStatus::NonFiniteInput: return "non-finite input";
    case CommandStatus::NonFiniteBraking: return "non-finite input: braking";
    case CommandStatus::InternalNonFinite: return "internal non-finite value: stopped";
    case CommandStatus::WaypointsDone: return "waypoints done: stopping";
  }
  return "unknown status " + std::to_string(static_cast<int>(status));
}

std::unique_ptr<FollowerController> makeFollowerController(const LawConfig& cfg,
                                                           const RobotLimits& self,
                                                           const FollowerSpec& spec) {
  return std::make_unique<SpecFollower>(cfg, self, spec);
}

}  // namespace visform::control
