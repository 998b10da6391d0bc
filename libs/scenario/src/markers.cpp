#include "visform/scenario/markers.hpp"

#include <string>

#include "visform/core/error.hpp"

namespace visform::scenario {

markers::OctagonGeometry markerGeometry(const Scenario& sc) {
  // scenario::MarkerConfig's defaults are libs/markers' defaults, so a scenario
  // without a markers section gets the geometry sized for the default camera.
  markers::OctagonGeometry g;
  g.face_width = sc.markers.face_width;
  g.face_height = sc.markers.face_height;
  g.apothem = sc.markers.radius;
  g.face_bottom = sc.markers.mount_height;
  g.faces = sc.markers.faces;
  try {
    g.validate();
  } catch (const core::InputError& e) {
    throw core::InputError(sc.path + ": markers: " + e.what());
  }
  return g;
}

markers::Family markerFamily(const Scenario& sc) {
  return markers::parseFamily(sc.markers.family);
}

void checkMarkerIds(const Scenario& sc) {
  const markers::Family family = markerFamily(sc);
  const int capacity = markers::familyInfo(family).robotCapacity();
  for (std::size_t i = 0; i < sc.robots.size(); ++i) {
    const RobotConfig& r = sc.robots[i];
    if (r.id >= 0 && r.id < capacity) continue;
    throw core::InputError(sc.path + ":" + std::to_string(r.line) + ": robots[" +
                           std::to_string(i) + "].id: robot " + std::to_string(r.id) +
                           " has no marker faces: family " +
                           std::string(markers::familyName(family)) + " numbers robots 0.." +
                           std::to_string(capacity - 1));
  }
}

}  // namespace visform::scenario
