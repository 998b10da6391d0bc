#include "visform/vision/detector.hpp"

#include <opencv2/imgproc.hpp>

#include "visform/core/error.hpp"

namespace visform::vision {

namespace {
const markers::Codebook& checked(const markers::Codebook* book) {
  if (!book) throw core::InputError("DetectorConfig.codebook must not be null");
  return *book;
}
}  // namespace

Detector::Detector(const DetectorConfig& config)
    : config_(config),
      thresholder_(config.threshold),
      quadDetector_(config.quads),
      reader_(checked(config.codebook), config.reader) {}

const Detections& Detector::detect(const cv::Mat& image) {
  return detect(image, cv::Rect(0, 0, image.cols, image.rows));
}

const Detections& Detector::detect(const cv::Mat& image, const cv::Rect& roi) {
  if (image.empty()) throw core::InputError("Detector::detect: empty image");
  if (image.depth() != CV_8U) throw core::InputError("Detector::detect: image must be 8-bit");
  if (image.channels() == 1) {
    gray_ = image;
  } else if (image.channels() == 3 || image.channels() == 4) {
    // Into a buffer of our own: gray_ may still share a caller's mono image.
    cv::extractChannel(image, green_, 1);  // green in BGR, RGB, BGRA and RGBA alike
    gray_ = green_;
  } else {
    throw core::InputError("Detector::detect: image must have 1, 3 or 4 channels");
  }
  const cv::Rect region = roi & cv::Rect(0, 0, gray_.cols, gray_.rows);
  out_.markers.clear();
  if (region.empty()) {  // nothing to look at
    noQuads_.clear();
    binary_ = &empty_;
    quads_ = &noQuads_;
    out_.contours = out_.quads = out_.rejected = 0;
    return out_;
  }
  binary_ = &thresholder_.apply(gray_(region));
  quads_ = &quadDetector_.detect(*binary_, gray_, region.tl());
  out_.contours = quadDetector_.contourCount();
  out_.quads = static_cast<int>(quads_->size());
  out_.rejected = 0;
  for (const Quad& q : *quads_) {
    const auto read = reader_.read(gray_, q);
    if (!read) {
      ++out_.rejected;
      continue;
    }
    Detection d;
    d.corners = q.corners;
    d.robot = read->match->robot;
    d.face = read->match->face;
    d.hamming = read->match->distance;
    d.bits = read->bits;
    d.quality = read->margin;
    d.contrast = read->contrast;
    out_.markers.push_back(d);
  }
  return out_;
}

}  // namespace visform::vision
