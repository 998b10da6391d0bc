#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "visform/core/rng.hpp"
#include "visform/vision/threshold.hpp"

namespace visform::vision {
namespace {

TEST(Otsu, ThresholdLandsBetweenModes) {
  core::Rng rng(3);
  for (int k = 0; k < 20; ++k) {
    const double lo = rng.uniform(20, 100), hi = rng.uniform(150, 235);
    Histogram h{};
    for (int i = 0; i < 5000; ++i) {
      const double v = rng.uniform() < 0.3 ? rng.normal(lo, 8) : rng.normal(hi, 8);
      ++h[std::clamp(static_cast<int>(v), 0, 255)];
    }
    const OtsuResult r = otsu(h);
    EXPECT_GT(r.threshold, lo + 16);
    EXPECT_LT(r.threshold, hi - 16);
    EXPECT_NEAR(r.dark_mean, lo, 3);
    EXPECT_NEAR(r.bright_mean, hi, 3);
  }
}

// Dark squares on a bright page under a strong left-to-right illumination
// gradient: the dark ink on the bright side is brighter than the white page
// on the dark side, so no single threshold separates them.
cv::Mat gradientImage(cv::Mat& truthDark) {
  core::Rng rng(4);
  cv::Mat img(480, 640, CV_8UC1);
  truthDark = cv::Mat::zeros(480, 640, CV_8UC1);
  for (int y = 0; y < 480; ++y) {
    for (int x = 0; x < 640; ++x) {
      const double light = 0.35 + 0.9 * x / 639.0;  // 0.35 .. 1.25
      const bool ink = ((x / 40) % 3 == 1) && ((y / 40) % 3 == 1);
      const double v = (ink ? 60.0 : 180.0) * light + rng.normal(0, 3);
      img.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(v);
      truthDark.at<std::uint8_t>(y, x) = ink ? 255 : 0;
    }
  }
  return img;
}

double errorRate(const cv::Mat& binary, const cv::Mat& truth) {
  cv::Mat diff;
  cv::compare(binary, truth, diff, cv::CMP_NE);
  return static_cast<double>(cv::countNonZero(diff)) / diff.total();
}

TEST(Threshold, ModifiedOtsuHandlesIlluminationGradientBetterThanGlobal) {
  cv::Mat truth;
  const cv::Mat img = gradientImage(truth);
  Thresholder global(ThresholdConfig{.method = ThresholdMethod::GlobalOtsu});
  Thresholder modified(ThresholdConfig{.method = ThresholdMethod::ModifiedOtsu});
  const double eg = errorRate(global.apply(img), truth);
  const double em = errorRate(modified.apply(img), truth);
  EXPECT_LT(em, 0.5 * eg) << "global " << eg << " modified " << em;
  EXPECT_LT(em, 0.03);
  // The thresholds follow the light: left column lower than right.
  const auto& t = modified.cellThresholds();
  EXPECT_LT(t[0], t[2]);
  EXPECT_LT(t[3], t[5]);
}

TEST(Threshold, AllMethodsSegmentAnEvenlyLitPage) {
  cv::Mat truth;
  core::Rng rng(5);
  cv::Mat img(240, 320, CV_8UC1);
  truth = cv::Mat::zeros(img.size(), CV_8UC1);
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      const bool ink = ((x / 20) % 3 == 1) && ((y / 20) % 3 == 1);
      img.at<std::uint8_t>(y, x) =
          cv::saturate_cast<std::uint8_t>((ink ? 40 : 200) + rng.normal(0, 5));
      truth.at<std::uint8_t>(y, x) = ink ? 255 : 0;
    }
  }
  for (auto m :
       {ThresholdMethod::ModifiedOtsu, ThresholdMethod::GlobalOtsu, ThresholdMethod::Adaptive}) {
    Thresholder t(ThresholdConfig{.method = m, .adaptive_block_size = 51});
    const double e = errorRate(t.apply(img), truth);
    // Adaptive mean thresholding misses the inside of 20 px blobs near their
    // centres only when the block is too small; with 51 px it is clean.
    EXPECT_LT(e, 0.02) << toString(m);
  }
}

}  // namespace
}  // namespace visform::vision
