// The vision service's region of interest (VisionCore, RoiConfig): after a
// frame that showed the leader, the next frames are searched around it; every
// full_every-th frame, and any frame whose region misses the leader, is
// searched whole, so the leader is seen in every frame all the same. The
// region widens by the pan's turn between two frames.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "face_scene.hpp"
#include "visform/scenario/scenario.hpp"
#include "two_robots.hpp"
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
