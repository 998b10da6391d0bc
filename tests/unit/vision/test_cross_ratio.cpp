#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "visform/core/rng.hpp"
#include "visform/vision/cross_ratio.hpp"

namespace visform::vision {
namespace {

// The cross-ratio construction equals the homography of the four corners.
TEST(CrossRatio, MatchesHomographyUnderRandomPerspective) {
  core::Rng rng(7);
  for (int k = 0; k < 200; ++k) {
    std::vector<cv::Point2f> src = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    std::vector<cv::Point2f> dst;
    // A random convex quad: a square under a random projective distortion.
    const double cx = rng.uniform(100, 500), cy = rng.uniform(100, 380), s = rng.uniform(20, 200);
    for (const auto& p : src) {
      dst.emplace_back(cx + s * (p.x - 0.5) + rng.uniform(-0.2, 0.2) * s,
                       cy + s * (p.y - 0.5) + rng.uniform(-0.2, 0.2) * s);
    }
    const cv::Mat H = cv::getPerspectiveTransform(src, dst);
    const CrossRatioGrid g({dst[0].x, dst[0].y}, {dst[1].x, dst[1].y}, {dst[2].x, dst[2].y},
                           {dst[3].x, dst[3].y});
    for (int j = 0; j < 20; ++j) {
      const double a = rng.uniform(-0.2, 1.2), b = rng.uniform(-0.2, 1.2);
      std::vector<cv::Point2f> in = {cv::Point2f(static_cast<float>(a), static_cast<float>(b))},
                               out;
      cv::perspectiveTransform(in, out, H);
      const Eigen::Vector2d q = g.map(a, b);
      EXPECT_NEAR(q.x(), out[0].x, 1e-3 * s);
      EXPECT_NEAR(q.y(), out[0].y, 1e-3 * s);
    }
    // eq 4.5: the centre is the image of (1/2, 1/2).
    std::vector<cv::Point2f> c = {{0.5f, 0.5f}}, co;
    cv::perspectiveTransform(c, co, H);
    EXPECT_NEAR(g.centre().x(), co[0].x, 1e-3 * s);
  }
}

TEST(CrossRatio, PointOnSegmentKeepsEndsAndMidpoint) {
  const Eigen::Vector2d p0(0, 0), pm(3, 1), p1(10, 10.0 / 3.0);
  EXPECT_LT((crossRatioPoint(p0, pm, p1, 0.0) - p0).norm(), 1e-12);
  EXPECT_LT((crossRatioPoint(p0, pm, p1, 1.0) - p1).norm(), 1e-12);
  EXPECT_LT((crossRatioPoint(p0, pm, p1, 0.5) - pm).norm(), 1e-12);
}

}  // namespace
}  // namespace visform::vision
