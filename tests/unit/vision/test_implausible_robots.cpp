// Physically impossible observations are dropped (RobotObserver's
// separation check), and the scene that gave visform-vision-bench its wrong
// ID (seed 7, frame 6703, before the bench stopped placing robots inside each
// other) is no longer misreported.
//
// In that scene robots 1 and 5 stand 8 cm apart (their octagons cut into each
// other). Where robot 1's face meets robot 5's face at the same depth the
// image holds a perfect black-bordered rectangle spliced from two codes, and
// it decodes at Hamming distance 1 as robot 11, face 3, a robot that is not
// there. Every border cell is dark and the white panel is intact, so the
// reader's occlusion guards cannot see it; its pose, however, puts robot 11's
// octagon 7 cm from robot 5's, which solid robots cannot do.
#include <gtest/gtest.h>

#include <algorithm>

#include "visform/core/rng.hpp"
#include "visform/markers/family.hpp"
#include "visform/render/camera.hpp"
#include "visform/render/renderer.hpp"
#include "visform/vision/detector.hpp"
#include "visform/vision/observation.hpp"

namespace visform::vision {
namespace {

const render::Intrinsics kIntrinsics =
    render::Intrinsics::fromFov(640, 480, 1.0471975511965976);  // the bench's camera
const render::CameraMount kMount{0.1, 0.28, 0.0};

render::SceneRobot robotAt(int id, double x, double y, double theta) {
  render::SceneRobot r;
  r.id = id;
  r.pose = core::Pose2{x, y, theta};
  return r;
}

// Is side `face` of `robot` turned towards the camera (the bench's test)?
bool facesCamera(const render::SceneRobot& robot, int face) {
  const markers::FaceFrame f = markers::faceFrame(robot.markers, face);
  const Eigen::Isometry3d world = render::robotToWorld(robot.pose);
  const Eigen::Vector3d eye = render::cameraWorldPose(core::Pose2{}, kMount, 0.0).translation();
  return (world.linear() * f.normal).dot(eye - world * f.centre) > 0.0;
}

TEST(ImplausibleRobots, FormerBenchMisreadIsNotReported) {
  // visform-vision-bench --seed 7, frame 6703 (7 robots, lighting gain 1.14),
  // generated before scenes kept robots apart.
  render::Scene scene;
  scene.robots = {robotAt(8, 3.2577870338392061, 1.1250523710817162, -0.07796579702242612),
                  robotAt(0, 4.3015132267393641, -1.4501886985215156, -1.0180266691499607),
                  robotAt(6, 3.1509760938460163, 0.5002942536733197, -0.45937921231448531),
                  robotAt(1, 1.8596584795412614, 0.42209551940999601, 1.5369962399973591),
                  robotAt(4, 4.4449458324084583, -0.86292357936497355, -1.4409265702256564),
                  robotAt(5, 1.8509664446286431, 0.24501991222985137, -1.4922942763214595),
                  robotAt(9, 1.598470039592008, -0.21035336053104531, -0.47278427313174287)};
  render::Renderer renderer(render::RendererConfig{640, 480});
  render::CameraSpec spec;
  spec.intrinsics = kIntrinsics;
  spec.world_from_camera = render::cameraWorldPose(core::Pose2{}, kMount, 0.0);
  render::Effects fx;
  fx.gain = 1.1431766573311528;
  core::Rng rng(1);
  const cv::Mat img = renderer.render(scene, spec, fx, rng);

  Detector detector;
  const Detections& det = detector.detect(img);
  // The detector alone still reads the spliced quad as robot 11: that is what
  // the observer has to catch (if this stops holding, the scene no longer
  // exercises the check and the test needs a new scene).
  const bool rawMisread = std::any_of(det.markers.begin(), det.markers.end(),
                                      [](const Detection& d) { return d.robot == 11; });
  EXPECT_TRUE(rawMisread) << "the detector no longer misreads this scene";

  const CameraModel camera{kIntrinsics.K(), kMount.d, kMount.height, kMount.tilt};
  RobotObserver observer(markers::OctagonGeometry{}, ObserverConfig{.seed_frames = 0});
  const auto seen = observer.observe(det, camera, 0.0);
  for (const RobotObservation& o : seen) {
    const auto it = std::find_if(scene.robots.begin(), scene.robots.end(),
                                 [&o](const render::SceneRobot& r) { return r.id == o.robot; });
    ASSERT_NE(it, scene.robots.end()) << "reported robot " << o.robot << " is not in the scene";
    for (int face : o.faces) EXPECT_TRUE(facesCamera(*it, face)) << o.robot << "/" << face;
  }
  const auto& dropped = observer.lastImplausible();
  EXPECT_NE(std::find(dropped.begin(), dropped.end(), 11), dropped.end());
  // Robot 5 (one clean face, Hamming 0) wins against the misread and stays.
  EXPECT_TRUE(std::any_of(seen.begin(), seen.end(),
                          [](const RobotObservation& o) { return o.robot == 5; }));
  // The same frame with the check off reports robot 11: the check is what
  // removes it.
  RobotObserver unchecked(markers::OctagonGeometry{},
                          ObserverConfig{.seed_frames = 0, .separation_tolerance = -1.0});
  const auto all = unchecked.observe(det, camera, 0.0);
  EXPECT_TRUE(
      std::any_of(all.begin(), all.end(), [](const RobotObservation& o) { return o.robot == 11; }));
}

// Two robots side by side, octagons `gap` m apart between their nearest
// faces, both turned towards the camera; `second` is the right one's id.
Detections twoRobots(double gap, int second, const markers::OctagonGeometry& g) {
  render::Scene scene;
  const double axisDist = 2.0 * g.apothem + gap;
  // Heading +x: the rear faces (side 4) look at the camera at the origin.
  scene.robots = {robotAt(2, 2.5 - g.centre_x, 0.5 * axisDist, 0.0),
                  robotAt(second, 2.5 - g.centre_x, -0.5 * axisDist, 0.0)};
  render::Renderer renderer(render::RendererConfig{640, 480});
  render::CameraSpec spec;
  spec.intrinsics = kIntrinsics;
  spec.world_from_camera = render::cameraWorldPose(core::Pose2{}, kMount, 0.0);
  Detector detector;
  return detector.detect(renderer.render(scene, spec));
}

TEST(ImplausibleRobots, TouchingRobotsAreBothKept) {
  const markers::OctagonGeometry g;
  const CameraModel camera{kIntrinsics.K(), kMount.d, kMount.height, kMount.tilt};
  // 1 cm between the octagons: as close as real robots get.
  const Detections det = twoRobots(0.01, 3, g);
  RobotObserver observer(g, ObserverConfig{.seed_frames = 0});
  const auto seen = observer.observe(det, camera, 0.0);
  EXPECT_EQ(seen.size(), 2u);
  EXPECT_TRUE(observer.lastImplausible().empty());
}

TEST(ImplausibleRobots, OverlappingObservationLosesToTheBetterSupportedOne) {
  const markers::OctagonGeometry g;
  const CameraModel camera{kIntrinsics.K(), kMount.d, kMount.height, kMount.tilt};
  Detections det = twoRobots(0.01, 3, g);
  // Move robot 3's faces onto robot 2's: keep one of robot 3's reads, give it
  // the corners of one of robot 2's faces and a Hamming distance of 1, as a
  // misread of robot 2's face would have.
  std::vector<Detection> two, three;
  for (const Detection& d : det.markers) (d.robot == 2 ? two : three).push_back(d);
  ASSERT_GE(two.size(), 2u);
  ASSERT_FALSE(three.empty());
  Detection fake = three.front();
  fake.corners = two.front().corners;
  fake.face = two.front().face;
  fake.hamming = 1;
  Detections spliced;
  spliced.markers = two;
  spliced.markers.push_back(fake);
  RobotObserver observer(g, ObserverConfig{.seed_frames = 0});
  const auto seen = observer.observe(spliced, camera, 0.0);
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen.front().robot, 2);
  ASSERT_EQ(observer.lastImplausible().size(), 1u);
  EXPECT_EQ(observer.lastImplausible().front(), 3);
}

}  // namespace
}  // namespace visform::vision
