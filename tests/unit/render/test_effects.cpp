#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "render_fixture.hpp"
#include "visform/markers/octagon_geometry.hpp"

namespace visform::render {
namespace {

using testing::pixelOf;
using testing::RenderTest;

class EffectsTest : public RenderTest {
 protected:
  void SetUp() override {
    RenderTest::SetUp();
    if (renderer == nullptr) return;
    scene.robots = {robotAt(1, 1.2, 0.25), robotAt(2, 4.0, -0.4)};
    clean = renderer->render(scene, camera());
  }

  cv::Mat withEffects(const Effects& fx, std::uint64_t seed) {
    core::Rng rng(seed);
    return renderer->render(scene, camera(), fx, rng);
  }

  // Michelson contrast of the marker on side 4 of robot i (its black border
  // against the white panel beside it).
  double markerContrast(const cv::Mat& img, int i) {
    const SceneRobot& r = scene.robots[static_cast<std::size_t>(i)];
    const markers::FaceFrame f = markers::faceFrame(r.markers, 4);
    const double border = 0.5 * r.markers.face_width - 0.5 * r.markers.cellWidth();
    const double panel = 0.5 * (0.5 * r.markers.face_width + 0.5 * r.markers.sideLength());
    const Eigen::Vector2d b = pixelOf(camera(), r, f.toRobot(-border, 0.0));
    const Eigen::Vector2d w = pixelOf(camera(), r, f.toRobot(-panel, 0.0));
    const double dark = img.at<std::uint8_t>(int(std::lround(b.y())), int(std::lround(b.x())));
    const double light = img.at<std::uint8_t>(int(std::lround(w.y())), int(std::lround(w.x())));
    return (light - dark) / (light + dark);
  }

  Scene scene;
  cv::Mat clean;
};

TEST_F(EffectsTest, OffByDefault) {
  core::Rng rng(1);
  EXPECT_EQ(cv::norm(clean, renderer->render(scene, camera(), Effects{}, rng), cv::NORM_INF), 0.0);
}

TEST_F(EffectsTest, NoiseHasTheRequestedSigmaAndFollowsTheSeed) {
  Effects fx;
  fx.noise_stddev = 6.0;
  const cv::Mat a = withEffects(fx, 11);
  cv::Mat diff;
  cv::subtract(a, clean, diff, cv::noArray(), CV_32F);
  cv::Scalar mean;
  cv::Scalar stddev;
  cv::meanStdDev(diff, mean, stddev);
  EXPECT_NEAR(stddev[0], 6.0, 0.3);
  EXPECT_NEAR(mean[0], 0.0, 0.2);
  EXPECT_EQ(cv::norm(a, withEffects(fx, 11), cv::NORM_INF), 0.0);  // same seed, same image
  EXPECT_GT(cv::norm(a, withEffects(fx, 12), cv::NORM_L1), 1e5);   // another seed, other noise
  // Successive frames from one Rng differ.
  core::Rng rng(11);
  const cv::Mat f1 = renderer->render(scene, camera(), fx, rng);
  const cv::Mat f2 = renderer->render(scene, camera(), fx, rng);
  EXPECT_GT(cv::norm(f1, f2, cv::NORM_L1), 1e5);
}

TEST_F(EffectsTest, BlurSmoothsEdgesAndKeepsTheMean) {
  Effects fx;
  fx.blur_sigma = 1.5;
  const cv::Mat b = withEffects(fx, 1);
  auto sharpness = [](const cv::Mat& m) {
    cv::Mat lap;
    cv::Laplacian(m, lap, CV_32F);
    cv::Scalar mean;
    cv::Scalar stddev;
    cv::meanStdDev(lap, mean, stddev);
    return stddev[0];
  };
  EXPECT_LT(sharpness(b), 0.5 * sharpness(clean));
  EXPECT_NEAR(cv::mean(b)[0], cv::mean(clean)[0], 0.5);
  EXPECT_EQ(cv::norm(b, withEffects(fx, 2), cv::NORM_INF), 0.0);  // not random
}

TEST_F(EffectsTest, GainAndOffsetScaleGreyLevels) {
  Effects fx;
  fx.gain = 0.6;
  fx.offset = 20.0;
  const cv::Mat img = withEffects(fx, 1);
  for (cv::Point p : {cv::Point(10, 10), cv::Point(320, 40), cv::Point(600, 400)}) {
    const double before = clean.at<std::uint8_t>(p);
    EXPECT_NEAR(img.at<std::uint8_t>(p), 0.6 * before + 20.0, 1.01) << p;
  }
}

TEST_F(EffectsTest, GradientTiltsTheImage) {
  Effects fx;
  fx.gradient = Eigen::Vector2d(0.1, 0.0);  // grey levels per pixel, left to right
  const cv::Mat img = withEffects(fx, 1);
  const double left = img.at<std::uint8_t>(20, 20) - clean.at<std::uint8_t>(20, 20);
  const double right = img.at<std::uint8_t>(20, 620) - clean.at<std::uint8_t>(20, 620);
  EXPECT_NEAR(right - left, 0.1 * 600, 2.0);
  EXPECT_NEAR(left + right, 0.0, 2.0);  // zero at the image centre
}

TEST_F(EffectsTest, FogLowersContrastMoreWithDepth) {
  Effects fx;
  fx.fog_density = 0.3;
  fx.fog_grey = 0.8;
  const cv::Mat img = withEffects(fx, 1);
  const double nearBefore = markerContrast(clean, 0);
  const double farBefore = markerContrast(clean, 1);
  const double nearAfter = markerContrast(img, 0);
  const double farAfter = markerContrast(img, 1);
  EXPECT_GT(nearBefore, 0.7);
  EXPECT_GT(farBefore, 0.7);
  EXPECT_LT(nearAfter, nearBefore);
  EXPECT_LT(farAfter / farBefore, 0.6 * nearAfter / nearBefore);
  // The sky is at infinite distance: pure fog.
  EXPECT_NEAR(img.at<std::uint8_t>(5, 5), 0.8 * 255, 1.0);
}

}  // namespace
}  // namespace visform::render
