#pragma once
// Thresholding of §4.2.3: Otsu's discriminant threshold and the thesis'
// modified Otsu (9 disjoint + 4 overlapping regions, thresholds averaged),
// plus OpenCV's adaptive threshold as an alternative.
//
// Output convention: a binary CV_8UC1 image with 255 on dark pixels (the
// marker ink) and 0 elsewhere, ready for cv::findContours.

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>

namespace visform::vision {

enum class ThresholdMethod { ModifiedOtsu, GlobalOtsu, Adaptive };

const char* toString(ThresholdMethod m);

using Histogram = std::array<std::uint32_t, 256>;

struct OtsuResult {
  int threshold = 127;      // t*: pixels <= t are dark (group A)
  double dark_mean = 0.0;    // M1(t*)
  double bright_mean = 0.0;  // M2(t*)
  std::uint64_t count = 0;  // pixels in the histogram
};

// t* = argmax sigma_B^2(j) = w1 w2 (M1 - M2)^2 / (w1 + w2) (§4.2.3).
OtsuResult otsu(const Histogram& h);

struct ThresholdConfig {
  ThresholdMethod method = ThresholdMethod::ModifiedOtsu;
  // Modified Otsu: a region whose two Otsu classes are closer than this
  // (grey levels) holds no ink and does not vote; if no region votes, the
  // global Otsu threshold is used.
  double min_region_contrast = 30.0;
  // Histograms are built from every `histogram_step`-th row and column.
  int histogram_step = 2;
  // Adaptive: OpenCV ADAPTIVE_THRESH_MEAN_C block size (odd) and offset C.
  int adaptive_block_size = 31;
  double adaptive_c = 7.0;
};

class Thresholder {
 public:
  explicit Thresholder(const ThresholdConfig& config = {});

  // Binary image of `gray` (CV_8UC1), valid until the next call; buffers are reused.
  const cv::Mat& apply(const cv::Mat& gray);

  // Modified Otsu only: the 3x3 grid of per-cell thresholds used by the last
  // call (each the average of its disjoint region's and of the overlapping
  // regions that contain it), interpolated bilinearly between cell centres.
  const std::array<double, 9>& cellThresholds() const { return cellThresholds_; }

  const ThresholdConfig& config() const { return config_; }

 private:
  void modifiedOtsu(const cv::Mat& gray);
  ThresholdConfig config_;
  cv::Mat binary_;
  cv::Mat thresholdMap_;
  std::array<Histogram, 36> hist_{};  // 6x6 sub-cells
  std::array<double, 9> cellThresholds_{};
};

}  // namespace visform::vision
