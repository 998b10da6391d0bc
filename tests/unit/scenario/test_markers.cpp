// The scenario's marker section as libs/markers types (visform::scenario_markers).
#include <gtest/gtest.h>

#include <string>

#include "visform/core/error.hpp"
#include "visform/scenario/markers.hpp"

using namespace visform;

namespace {

std::string withMarkers(const std::string& markers) {
  return "name: m\n"
         "time: {dt: 0.01, duration: 1}\n" +
         markers +
         "robots:\n"
         "  - {id: 1, pose: [0, 0, 0], trajectory: {type: line, v: 1.0}}\n"
         "  - {id: 2, pose: [-2, 0, 0], follow: {leader: 1, ell: 2.0, alpha_deg: 0}}\n";
}

}  // namespace

TEST(ScenarioMarkers, TheMarkerSectionBecomesTheOctagon) {
  const auto sc = scenario::parseScenario(
      withMarkers("markers: {face_width: 0.12, face_height: 0.15, radius: 0.2, mount_height: 0.1, "
                  "family: aruco4x4_50}\n"),
      "m.yaml");
  const markers::OctagonGeometry g = scenario::markerGeometry(sc);
  EXPECT_DOUBLE_EQ(g.face_width, 0.12);
  EXPECT_DOUBLE_EQ(g.face_height, 0.15);
  EXPECT_DOUBLE_EQ(g.apothem, 0.2);
  EXPECT_DOUBLE_EQ(g.face_bottom, 0.1);
  EXPECT_EQ(scenario::markerFamily(sc), markers::Family::Aruco4x4_50);
}

TEST(ScenarioMarkers, WithoutAMarkerSectionTheOctagonIsLibsMarkersDefault) {
  const auto sc = scenario::parseScenario(withMarkers(""), "m.yaml");
  const markers::OctagonGeometry g = scenario::markerGeometry(sc);
  const markers::OctagonGeometry d;
  EXPECT_DOUBLE_EQ(g.face_width, d.face_width);
  EXPECT_DOUBLE_EQ(g.face_height, d.face_height);
  EXPECT_DOUBLE_EQ(g.apothem, d.apothem);
  EXPECT_DOUBLE_EQ(g.face_bottom, d.face_bottom);
  EXPECT_EQ(scenario::markerFamily(sc), markers::Family::Visform);
  EXPECT_EQ(scenario::markerFamily(scenario::parseScenario(
                withMarkers("markers: {family: tag36h11}\n"), "m.yaml")),
            markers::Family::AprilTag36h11);
}

TEST(ScenarioMarkers, AnImpossibleOctagonNamesTheScenarioFile) {
  // A face wider than an octagon side of radius 0.1 m (0.083 m).
  const auto sc = scenario::parseScenario(withMarkers("markers: {face_width: 0.2, radius: 0.1}\n"),
                                          "wide.yaml");
  try {
    scenario::markerGeometry(sc);
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("wide.yaml: markers: ", 0), 0U) << what;
    EXPECT_NE(what.find("face_width"), std::string::npos) << what;
  }
}

// A robot id the family has no faces for is refused with its line, before any
// process starts (visform-scenario-info calls this for the launcher).
TEST(ScenarioMarkers, ARobotIdWithoutMarkerFacesIsAnError) {
  const auto ok = scenario::parseScenario(withMarkers(""), "m.yaml");
  EXPECT_NO_THROW(scenario::checkMarkerIds(ok));
  std::string text = withMarkers("");
  text.replace(text.find("id: 2"), 5, "id: 44");
  const auto far = scenario::parseScenario(text, "m.yaml");
  try {
    scenario::checkMarkerIds(far);
    FAIL() << "robot 44 accepted";
  } catch (const core::InputError& e) {
    EXPECT_STREQ(e.what(),
                 "m.yaml:5: robots[1].id: robot 44 has no marker faces: family visform numbers "
                 "robots 0..43");
  }
  // aruco's 50 ids cover the 5 rear faces of 10 robots.
  std::string aruco = withMarkers("markers: {family: aruco4x4_50}\n");
  aruco.replace(aruco.find("id: 2"), 5, "id: 10");
  try {
    scenario::checkMarkerIds(scenario::parseScenario(aruco, "m.yaml"));
    FAIL() << "robot 10 accepted with aruco";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("robots[1].id: robot 10 has no marker faces: family aruco4x4_50 numbers robots 0..9"),
              std::string::npos)
        << e.what();
  }
}
