// The vision service's region of interest (VisionCore, RoiConfig): after a
// frame that showed the leader, the next frames are searched around it; every
// full_every-th frame, and any frame whose region misses the leader, is
// searched whole, so the leader is seen in every frame all the same. The
// region widens by the pan's turn between two frames.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "face_scene.hpp"
#include "two_robots.hpp"
#include "visform/core/error.hpp"
#include "visform/scenario/scenario.hpp"
#include "vision_core.hpp"

using namespace visform;

namespace {

using vision_service::testing::kTwoRobots;

// Robot 1's face 4 at (x, 0, z) in front of the camera of `core`.
cv::Mat leaderAt(const vision_service::VisionCore& core, double x, double z = 1.4) {
  core::Rng rng(5);
  cv::Mat img = vision::testing::background(rng);
  vision::RigidPose p;
  p.t = Eigen::Vector3d(x, 0.0, z);
  vision::testing::drawFace(img, core.camera().K, p, 1, 4);
  return img;
}

bool seesLeader(const std::vector<vision::RobotObservation>& seen) {
  for (const auto& o : seen)
    if (o.robot == 1) return true;
  return false;
}

}  // namespace

TEST(VisionRoi, AroundTheLeaderWithAWholeFrameEveryEighth) {
  const auto sc = scenario::parseScenario(kTwoRobots);
  vision_service::VisionCore core(sc, 2);
  const cv::Mat img = leaderAt(core, 0.0);
  for (int k = 0; k < 20; ++k) EXPECT_TRUE(seesLeader(core.process(img, 0.0))) << k;
  EXPECT_EQ(core.wholeFrames(), 3);  // frames 0, 8 and 16
}

TEST(VisionRoi, ALeaderOutsideTheRegionIsFoundInTheSameFrame) {
  const auto sc = scenario::parseScenario(kTwoRobots);
  vision_service::VisionCore core(sc, 2);
  ASSERT_TRUE(seesLeader(core.process(leaderAt(core, 0.0), 0.0)));
  ASSERT_TRUE(seesLeader(core.process(leaderAt(core, 0.0), 0.0)));
  EXPECT_EQ(core.wholeFrames(), 1);
  // 0.5 m to the side: ~200 px away, far outside the region.
  EXPECT_TRUE(seesLeader(core.process(leaderAt(core, -0.5), 0.0)));
  EXPECT_EQ(core.wholeFrames(), 2);
  // And from there on around its new place.
  EXPECT_TRUE(seesLeader(core.process(leaderAt(core, -0.5), 0.0)));
  EXPECT_EQ(core.wholeFrames(), 2);
}

TEST(VisionRoi, ThePansTurnWidensTheRegion) {
  const auto sc = scenario::parseScenario(kTwoRobots);
  // The face moves ~60 px between frames, more than the region's fixed margin
  // (32 px for a face ~55 px wide) ...
  const double shift_m = 0.15;
  {
    vision_service::VisionCore core(sc, 2);
    ASSERT_TRUE(seesLeader(core.process(leaderAt(core, 0.0), 0.0)));
    EXPECT_TRUE(seesLeader(core.process(leaderAt(core, shift_m), 0.0)));
    EXPECT_EQ(core.wholeFrames(), 2) << "the fixed margin alone should miss it";
  }
  // ... but not more than the margin plus a 0.12 rad turn of the pan (~66 px).
  vision_service::VisionCore core(sc, 2);
  ASSERT_TRUE(seesLeader(core.process(leaderAt(core, 0.0), 0.0)));
  EXPECT_TRUE(seesLeader(core.process(leaderAt(core, shift_m), 0.12)));
  EXPECT_EQ(core.wholeFrames(), 1);
}

TEST(VisionRoi, OffSearchesEveryFrameWhole) {
  const auto sc = scenario::parseScenario(kTwoRobots);
  vision_service::RoiConfig off;
  off.enabled = false;
  vision_service::VisionCore core(sc, 2, {}, off);
  const cv::Mat img = leaderAt(core, 0.0);
  for (int k = 0; k < 10; ++k) EXPECT_TRUE(seesLeader(core.process(img, 0.0))) << k;
  EXPECT_EQ(core.wholeFrames(), 10);
}

TEST(VisionRoi, NoLeaderInViewMeansWholeFrames) {
  const auto sc = scenario::parseScenario(kTwoRobots);
  vision_service::VisionCore core(sc, 2);
  core::Rng rng(9);
  const cv::Mat empty = vision::testing::background(rng);
  for (int k = 0; k < 5; ++k) EXPECT_FALSE(seesLeader(core.process(empty, 0.0)));
  EXPECT_EQ(core.wholeFrames(), 5);
}

// The readout window (VisionCore::window): what the camera is asked to send
// next. A window around the leader, read out alone, gives the observation
// the whole frame gives.
TEST(VisionWindow, AWindowAroundTheLeaderSeesWhatTheWholeFrameSees) {
  const auto sc = scenario::parseScenario(kTwoRobots);
  vision_service::VisionCore core(sc, 2);
  EXPECT_FALSE(core.window(0.0)) << "nothing seen yet: the whole frame";
  const cv::Mat img = leaderAt(core, 0.1);
  const auto whole = core.process(img, 0.0);
  ASSERT_TRUE(seesLeader(whole));
  const auto w = core.window(0.0);
  ASSERT_TRUE(w);
  EXPECT_LT(w->area(), img.total() / 4) << *w;
  EXPECT_EQ(*w & cv::Rect(0, 0, img.cols, img.rows), *w);
  const cv::Mat part = img(*w).clone();  // what a camera reading out the window sends
  const auto seen = core.process(part, 0.0, *w);
  ASSERT_TRUE(seesLeader(seen));
  EXPECT_EQ(core.windowFrames(), 1);
  EXPECT_EQ(core.wholeFrames(), 1);
  // Corners in the whole frame's pixels: the same pose.
  EXPECT_NEAR(seen[0].vars.ell, whole[0].vars.ell, 1e-9);
  EXPECT_NEAR(seen[0].vars.alpha, whole[0].vars.alpha, 1e-9);
  EXPECT_NEAR(seen[0].vars.theta, whole[0].vars.theta, 1e-9);
}

TEST(VisionWindow, EveryEighthFrameIsAskedForWhole) {
  const auto sc = scenario::parseScenario(kTwoRobots);
  vision_service::VisionCore core(sc, 2);
  const cv::Mat img = leaderAt(core, 0.0);
  std::optional<cv::Rect> w;
  std::vector<int> whole_at;
  for (int k = 0; k < 20; ++k) {
    if (!w) whole_at.push_back(k);
    EXPECT_TRUE(seesLeader(w ? core.process(img(*w).clone(), 0.0, *w) : core.process(img, 0.0)))
        << k;
    w = core.window(0.0);
  }
  EXPECT_EQ(whole_at, (std::vector<int>{0, 8, 16}));
  EXPECT_EQ(core.wholeFrames(), 3);
  EXPECT_EQ(core.windowFrames(), 17);
}

TEST(VisionWindow, ALeaderOutsideTheWindowIsLostForThatFrameOnly) {
  const auto sc = scenario::parseScenario(kTwoRobots);
  vision_service::VisionCore core(sc, 2);
  ASSERT_TRUE(seesLeader(core.process(leaderAt(core, 0.0), 0.0)));
  const auto w = core.window(0.0);
  ASSERT_TRUE(w);
  // 0.5 m to the side: ~200 px away, outside the window.
  const cv::Mat moved = leaderAt(core, -0.5);
  EXPECT_FALSE(seesLeader(core.process(moved(*w).clone(), 0.0, *w)));
  EXPECT_FALSE(core.window(0.0)) << "the next frame is whole";
  EXPECT_TRUE(seesLeader(core.process(moved, 0.0)));
  EXPECT_TRUE(core.window(0.0));
}

TEST(VisionWindow, ThePansTurnWidensTheWindow) {
  const auto sc = scenario::parseScenario(kTwoRobots);
  vision_service::VisionCore core(sc, 2);
  ASSERT_TRUE(seesLeader(core.process(leaderAt(core, 0.0), 0.0)));
  const auto still = core.window(0.0);
  const auto turning = core.window(0.1);  // f·0.1 rad ≈ 55 px more each side
  ASSERT_TRUE(still && turning);
  const double f = core.camera().K(0, 0);
  EXPECT_NEAR(turning->width - still->width, 2 * f * 0.1, 3.0);
  EXPECT_EQ(turning->height, still->height);
}

TEST(VisionWindow, OffAsksForWholeFrames) {
  const auto sc = scenario::parseScenario(kTwoRobots);
  vision_service::RoiConfig off;
  off.enabled = false;
  vision_service::VisionCore core(sc, 2, {}, off);
  ASSERT_TRUE(seesLeader(core.process(leaderAt(core, 0.0), 0.0)));
  EXPECT_FALSE(core.window(0.0));
}

TEST(VisionWindow, AnImageThatIsNotItsWindowIsAnInputError) {
  const auto sc = scenario::parseScenario(kTwoRobots);
  vision_service::VisionCore core(sc, 2);
  const cv::Mat img = leaderAt(core, 0.0);
  EXPECT_THROW(core.process(img(cv::Rect(0, 0, 100, 80)).clone(), 0.0, cv::Rect(0, 0, 90, 80)),
               core::InputError);
  EXPECT_THROW(core.process(img(cv::Rect(0, 0, 100, 80)).clone(), 0.0, cv::Rect(600, 0, 100, 80)),
               core::InputError);  // not inside the 640x480 frame
}
