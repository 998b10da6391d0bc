#pragma once
// The marker detector of §4.1–4.2 (Fig. 4.4): green channel → threshold →
// external contours → quads with four strong corners → cross-ratio ID
// reading → Hamming match. One call does the job:
//
//   vision::Detector det(vision::DetectorConfig{});
//   const vision::Detections& d = det.detect(image);  // mono8 or 3-channel
//
// A Detector reuses its buffers across calls (no per-frame heap churn once
// warmed up); it is not thread-safe, use one per thread.

#include <array>
#include <opencv2/core.hpp>
#include <vector>

#include "visform/markers/codebook.hpp"
#include "visform/vision/code_reader.hpp"
#include "visform/vision/quad_detector.hpp"
#include "visform/vision/threshold.hpp"

namespace visform::vision {

struct DetectorConfig {
  ThresholdConfig threshold{};
  QuadConfig quads{};
  CodeReaderConfig reader{};
  // Codebook to match against (not owned; must outlive the Detector).
  const markers::Codebook* codebook = &markers::Codebook::standard();
};

struct Detection {
  // Sub-pixel corners, top-left, top-right, bottom-right, bottom-left, in the
  // order of markers::faceCorners().
  std::array<cv::Point2f, 4> corners;
  int robot = 0;
  int face = 0;     // octagon side
  int hamming = 0;  // distance of the read to its codeword (< dmin/2)
  markers::Bits bits = 0;
  double quality = 0.0;   // CodeRead::margin in [0, 1]
  double contrast = 0.0;  // grey levels
};

struct Detections {
  std::vector<Detection> markers;
  int contours = 0;  // external contours in the binary image
  int quads = 0;     // contours that passed the quad tests
  int rejected = 0;  // quads whose code was not accepted
};

class Detector {
 public:
  explicit Detector(const DetectorConfig& config = {});

  // Detects the markers of a CV_8UC1 image or the green channel of a
  // CV_8UC3/CV_8UC4 image (§4.2.2). The result is valid until the next call.
  const Detections& detect(const cv::Mat& image);
  // The same, looking only inside `roi` (clipped to the image): threshold and
  // contours run on the region alone, corners and codes are read on the whole
  // image, and a marker cut by the region's edge is rejected. Lets a tracker
  // skip the rest of the frame (services/vision/vision_core.hpp says when).
  const Detections& detect(const cv::Mat& image, const cv::Rect& roi);

  // Intermediate images of the last call (for tools and debugging; binary()
  // covers the last call's region only).
  const cv::Mat& gray() const { return gray_; }
  const cv::Mat& binary() const { return *binary_; }
  const std::vector<Quad>& lastQuads() const { return *quads_; }

  const DetectorConfig& config() const { return config_; }

 private:
  DetectorConfig config_;
  Thresholder thresholder_;
  QuadDetector quadDetector_;
  CodeReader reader_;
  cv::Mat gray_;   // the caller's mono image or green_
  cv::Mat green_;  // green channel buffer, reused
  const cv::Mat* binary_ = nullptr;
  const std::vector<Quad>* quads_ = nullptr;
  cv::Mat empty_;              // binary() after an empty region
  std::vector<Quad> noQuads_;  // lastQuads() after an empty region
  Detections out_;
};

}  // namespace visform::vision
