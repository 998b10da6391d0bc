// A two-leader follower's pan (VisionCore::panCommand): the middle of both
// leaders while they keep their designed distance; once they are seen much
// further apart (one stood while the other moved on: a dead robot brakes and
// stays in view), only the leader ahead, and the other is no longer looked
// for around it (that would hold the kept one at an image edge).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <opencv2/core.hpp>
#include <vector>

#include "face_scene.hpp"
#include "visform/formation/shape.hpp"
#include "visform/scenario/scenario.hpp"
#include "vision_core.hpp"

using namespace visform;

namespace {

constexpr const char* kThree = R"(name: three
seed: 1
time: {dt: 0.01, duration: 3, measurement_period: 0.03}
robots:
  - {id: 1, pose: [0, 0, 0], trajectory: {type: line, v: 0.5}}
  - {id: 2, pose: [-1.1, -1, 0], follow: {leader: 1, ell: 1.4142, alpha_deg: 45}}
  - {id: 3, pose: [-2.4, -0.3, 0], follow: {leaders: [1, 2], ell: [2.4, 1.3]}}
)";

struct Scene {
  scenario::Scenario sc = scenario::parseScenario(kThree);
  std::map<int, Eigen::Vector2d> rel;  // leaders' axles from robot 3's, designed [m]
  Scene() {
    std::map<int, double> offsets;
    for (const auto& r : sc.robots) offsets[r.id] = r.limits.d;
    const auto shape = formation::designedShape(sc.graph, offsets);
    for (int id : {1, 2}) rel[id] = shape.at(id).axle - shape.at(3).axle;
  }
  // Robot 3's camera image (pan 0) of the leaders' rear faces, each `ahead`
  // metres further ahead than designed; a leader left out is not drawn.
  cv::Mat image(const vision_service::VisionCore& core, std::map<int, double> ahead) const {
    core::Rng rng(5);
    cv::Mat img = vision::testing::background(rng);
    for (const auto& [id, extra] : ahead) {
      vision::RigidPose p;  // camera: x right, z ahead; the rear face 0.25 m behind the axle
      p.t = Eigen::Vector3d(-rel.at(id).y(), 0.0, rel.at(id).x() + extra - 0.1 - 0.25);
      vision::testing::drawFace(img, core.camera().K, p, id, 4);
    }
    return img;
  }
};

double bearingOf(const std::vector<vision::RobotObservation>& seen, int id) {
  for (const auto& o : seen)
    if (o.robot == id) return o.vars.theta_t;
  ADD_FAILURE() << "robot " << id << " not seen";
  return NAN;
}

}  // namespace

TEST(PanTwoLeaders, KeepsTheLeaderAheadOnceTheTwoAreApart) {
  const Scene s;
  const vision_service::PanConfig pan;
  vision_service::VisionCore core(s.sc, 3);
  // Formed: the pan aims between both.
  for (int k = 0; k < 5; ++k) {
    const auto seen = core.process(s.image(core, {{1, 0.0}, {2, 0.0}}), 0.0);
    EXPECT_NEAR(core.panCommand(0.0), pan.gain * 0.5 * (bearingOf(seen, 1) + bearingOf(seen, 2)), 1e-9);
  }
  // Robot 1 moved on 0.9 m, robot 2 stood: only robot 1 steers the pan.
  for (int k = 0; k < 5; ++k) {
    const auto seen = core.process(s.image(core, {{1, 0.9}, {2, 0.0}}), 0.0);
    EXPECT_NEAR(core.panCommand(0.0), pan.gain * bearingOf(seen, 1), 1e-9) << k;
  }
  // Robot 2 out of view: the pan stays on robot 1 and does not look around it.
  for (int k = 0; k < pan.hold_frames + 2 * pan.look_frames; ++k) {
    const auto seen = core.process(s.image(core, {{1, 0.9}}), 0.0);
    EXPECT_NEAR(core.panCommand(0.0), pan.gain * bearingOf(seen, 1), 1e-9) << k;
  }
}

TEST(PanTwoLeaders, LooksAroundTheOneSeenWhenTheOtherIsMerelyOutOfView) {
  // Without the two seen apart, one leader out of view is looked for: after
  // hold_frames the seen one is held near an image edge.
  const Scene s;
  const vision_service::PanConfig pan;
  vision_service::VisionCore core(s.sc, 3);
  for (int k = 0; k < 5; ++k) core.process(s.image(core, {{1, 0.0}, {2, 0.0}}), 0.0);
  double shifted = 0.0;
  for (int k = 0; k < pan.hold_frames + pan.look_frames; ++k) {
    const auto seen = core.process(s.image(core, {{1, 0.0}}), 0.0);
    shifted = std::max(shifted, std::abs(core.panCommand(0.0) - pan.gain * bearingOf(seen, 1)));
  }
  EXPECT_GT(shifted, 0.2);
}
