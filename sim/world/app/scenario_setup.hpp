#pragma once
// Scenario (libs/scenario) → the world's own setup and tick protocol.

#include "visform/scenario/scenario.hpp"
#include "visform/world/world.hpp"
#include "visform/world/world_core.hpp"

namespace visform::world {

WorldSetup setupFromScenario(const scenario::Scenario& sc);
// The scenario's ticks, frames and camera; command_timeout_s and
// first_tick_grace_s are the caller's.
ProtocolConfig protocolFromScenario(const scenario::Scenario& sc, bool lockstep);

}  // namespace visform::world
