#include "peers.hpp"

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include <opencv2/aruco.hpp>

#include "visform/markers/family.hpp"
#include "visform/vision/quad_detector.hpp"

namespace visform::bench {

namespace {

bool fill(vision::Detection& d, markers::Family family, int id,
          const std::array<cv::Point2f, 4>& corners) {
  const auto f = markers::faceFromTagId(family, id);
  if (!f) return false;
  d.robot = f->robot;
  d.face = f->face;
  d.corners = vision::orderCorners(corners);  // faces are upright
  d.quality = 1.0;
  return true;
}

}  // namespace

struct AprilTagDetector::Impl {
  apriltag_family_t* family = nullptr;
  apriltag_detector_t* detector = nullptr;
};

AprilTagDetector::AprilTagDetector(double quadDecimate) : impl_(std::make_unique<Impl>()) {
  impl_->family = tag36h11_create();
  impl_->detector = apriltag_detector_create();
  apriltag_detector_add_family(impl_->detector, impl_->family);
  impl_->detector->quad_decimate = static_cast<float>(quadDecimate);
  impl_->detector->nthreads = 1;
}

AprilTagDetector::~AprilTagDetector() {
  apriltag_detector_destroy(impl_->detector);
  tag36h11_destroy(impl_->family);
}

const vision::Detections& AprilTagDetector::detect(const cv::Mat& gray) {
  out_.markers.clear();
  image_u8_t im{gray.cols, gray.rows, static_cast<int32_t>(gray.step[0]),
                const_cast<uint8_t*>(gray.data)};
  zarray_t* dets = apriltag_detector_detect(impl_->detector, &im);
  for (int i = 0; i < zarray_size(dets); ++i) {
    apriltag_detection_t* det = nullptr;
    zarray_get(dets, i, &det);
    std::array<cv::Point2f, 4> c;
    for (int k = 0; k < 4; ++k) {
      c[k] = cv::Point2f(static_cast<float>(det->p[k][0]), static_cast<float>(det->p[k][1]));
    }
    vision::Detection d;
    d.hamming = det->hamming;
    if (fill(d, markers::Family::AprilTag36h11, det->id, c)) out_.markers.push_back(d);
  }
  apriltag_detections_destroy(dets);
  return out_;
}

struct ArucoDetector::Impl {
  cv::Ptr<cv::aruco::Dictionary> dictionary;
  cv::Ptr<cv::aruco::DetectorParameters> params;
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
};

ArucoDetector::ArucoDetector() : impl_(std::make_unique<Impl>()) {
  impl_->dictionary = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  impl_->params = cv::aruco::DetectorParameters::create();
  impl_->params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
}

ArucoDetector::~ArucoDetector() = default;

const vision::Detections& ArucoDetector::detect(const cv::Mat& gray) {
  out_.markers.clear();
  cv::aruco::detectMarkers(gray, impl_->dictionary, impl_->corners, impl_->ids, impl_->params);
  for (std::size_t i = 0; i < impl_->ids.size(); ++i) {
    std::array<cv::Point2f, 4> c;
    for (int k = 0; k < 4; ++k) c[k] = impl_->corners[i][k];
    vision::Detection d;
    if (fill(d, markers::Family::Aruco4x4_50, impl_->ids[i], c)) out_.markers.push_back(d);
  }
  return out_;
}

}  // namespace visform::bench
