// The vision service's pan search (VisionCore::panCommand with no leader in
// view): it must sweep one step per frame whether the joint has reached the
// last command when the next frame is taken (no latency) or not yet
// (lockstep camera.latency one period: the frame shows the pan before it).
#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/core.hpp>
#include <vector>

#include "two_robots.hpp"
#include "vision_core.hpp"
#include "visform/scenario/scenario.hpp"

using namespace visform;

namespace {

using vision_service::testing::kTwoRobots;

// Commands of `frames` frames with nothing in view. The joint ends each frame
// at the command of `lag` frames before (0: the last one), moving at most
// `rate` per frame.
std::vector<double> sweep(int frames, int lag, double rate = 1e9) {
  const auto sc = scenario::parseScenario(kTwoRobots);
  vision_service::VisionCore core(sc, 2);
  const cv::Mat blank(sc.camera.height, sc.camera.width, CV_8UC1, cv::Scalar(128));
  std::vector<double> cmds, pans{0.0};
  for (int k = 0; k < frames; ++k) {
    const double pan = pans.back();
    core.process(blank, pan);
    cmds.push_back(core.panCommand(pan));
    const int i = static_cast<int>(cmds.size()) - 1 - lag;
    const double target = i >= 0 ? cmds[static_cast<std::size_t>(i)] : 0.0;
    pans.push_back(pan + std::clamp(target - pan, -rate, rate));
  }
  return cmds;
}

}  // namespace

TEST(PanSweep, OneStepPerFrameWithoutLatency) {
  const auto c = sweep(10, 0);
  for (std::size_t k = 0; k < c.size(); ++k) EXPECT_NEAR(c[k], 0.06 * static_cast<double>(k + 1), 1e-12) << k;
}

TEST(PanSweep, OneStepPerFrameWhenTheFrameShowsThePanBeforeTheLastCommand) {
  // Stepping from the frame's pan alone advanced every other frame (half speed).
  const auto c = sweep(10, 1);
  for (std::size_t k = 0; k < c.size(); ++k) EXPECT_NEAR(c[k], 0.06 * static_cast<double>(k + 1), 1e-12) << k;
}

TEST(PanSweep, ReversesAtTheLimitAndNeverRunsAheadOfASlowJoint) {
  const auto c = sweep(80, 0);
  double top = 0;
  for (double x : c) top = std::max(top, x);
  EXPECT_NEAR(top, 1.5 + 0.06, 0.061);            // turns at sweep_limit 1.5
  EXPECT_LT(c.back(), top - 0.5);                 // and comes back
  const auto slow = sweep(30, 0, 0.02);           // joint: 0.02 rad per frame only
  for (std::size_t k = 0; k < slow.size(); ++k)
    EXPECT_LE(slow[k], 0.02 * static_cast<double>(k) + 2 * 0.06 + 1e-12) << k;  // <= 2 steps ahead
}
