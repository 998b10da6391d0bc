#pragma once
// Drawing of detections for visform-detect: quads, IDs and each robot's axes.

#include <opencv2/core.hpp>
#include <vector>

#include "visform/vision/detector.hpp"
#include "visform/vision/observation.hpp"

namespace visform::tools {

// A BGR copy of `image` with every quad outline (grey: rejected, green:
// decoded), "robot/face" labels and the x (red), y (green), z (blue) axes of
// each observed robot's frame, 0.1 m long.
cv::Mat annotate(const cv::Mat& image, const std::vector<vision::Quad>& quads,
                 const vision::Detections& detections,
                 const std::vector<vision::RobotObservation>& robots, const Eigen::Matrix3d& K);

}  // namespace visform::tools
