#pragma once
// The scenario's marker section as libs/markers types. The world draws with
// these and the vision service measures with the same ones.

#include "visform/markers/family.hpp"
#include "visform/markers/octagon_geometry.hpp"
#include "visform/scenario/scenario.hpp"

namespace visform::world {

// A scenario that leaves the marker sizes at their defaults gets
// markers::OctagonGeometry's defaults. Throws core::InputError naming the
// scenario when the octagon is impossible.
markers::OctagonGeometry markerGeometry(const scenario::Scenario& sc);
markers::Family markerFamily(const scenario::Scenario& sc);

}  // namespace visform::world
