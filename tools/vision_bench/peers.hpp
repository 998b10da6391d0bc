#pragma once
// The peer detectors of the comparison, each wrapped to return
// vision::Detections (corners top-left, top-right, bottom-right, bottom-left;
// robot and face from the family's tag-id mapping), one thread each.

#include <memory>
#include <opencv2/core.hpp>

#include "visform/vision/detector.hpp"

namespace visform::bench {

class AprilTagDetector {
 public:
  explicit AprilTagDetector(double quadDecimate);
  ~AprilTagDetector();
  AprilTagDetector(const AprilTagDetector&) = delete;
  AprilTagDetector& operator=(const AprilTagDetector&) = delete;
  const vision::Detections& detect(const cv::Mat& gray);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  vision::Detections out_;
};

class ArucoDetector {
 public:
  ArucoDetector();
  ~ArucoDetector();
  ArucoDetector(const ArucoDetector&) = delete;
  ArucoDetector& operator=(const ArucoDetector&) = delete;
  const vision::Detections& detect(const cv::Mat& gray);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  vision::Detections out_;
};

}  // namespace visform::bench
