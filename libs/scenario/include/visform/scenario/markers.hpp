#pragma once
// The scenario's marker section as libs/markers types. The world draws with
// these and the vision service measures with the same ones (target
// visform::scenario_markers: the scenario library itself needs no OpenCV).

#include "visform/markers/family.hpp"
#include "visform/markers/octagon_geometry.hpp"
#include "visform/scenario/scenario.hpp"

namespace visform::scenario {

// A scenario that leaves the marker sizes at their defaults gets
// markers::OctagonGeometry's defaults. Throws core::InputError naming the
// scenario when the octagon is impossible.
markers::OctagonGeometry markerGeometry(const Scenario& sc);
markers::Family markerFamily(const Scenario& sc);
// Throws core::InputError (file:line: robots[i].id: reason) for the first
// robot whose id the scenario's marker family has no faces for (visform:
// robots 0..43), so that a launcher refuses the scenario before it starts.
void checkMarkerIds(const Scenario& sc);

}  // namespace visform::scenario
