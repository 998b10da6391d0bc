#pragma once
// Scenario (libs/scenario) → the world's own setup.

#include "visform/scenario/scenario.hpp"
#include "visform/world/world.hpp"

namespace visform::world {

WorldSetup setupFromScenario(const scenario::Scenario& sc);

// Control ticks per camera frame (camera.period / time.dt, at least 1). The
// world and the controller service agree on it: frame n is taken at tick
// n · ticksPerFrame.
int ticksPerFrame(const scenario::Scenario& sc);

}  // namespace visform::world
