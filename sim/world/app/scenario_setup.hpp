#pragma once
// Scenario (libs/scenario) → the world's own setup.

#include "visform/scenario/scenario.hpp"
#include "visform/world/world.hpp"

namespace visform::world {

WorldSetup setupFromScenario(const scenario::Scenario& sc);

}  // namespace visform::world
