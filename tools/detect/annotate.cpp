#include "annotate.hpp"

#include <opencv2/imgproc.hpp>
#include <string>

namespace visform::tools {

namespace {
constexpr double kAxisLength = 0.1;  // m
const cv::Scalar kRejected(160, 160, 160), kDecoded(0, 220, 0), kLabel(0, 255, 255);
}  // namespace

cv::Mat annotate(const cv::Mat& image, const std::vector<vision::Quad>& quads,
                 const vision::Detections& detections,
                 const std::vector<vision::RobotObservation>& robots, const Eigen::Matrix3d& K) {
  cv::Mat out;
  if (image.channels() == 1) {
    cv::cvtColor(image, out, cv::COLOR_GRAY2BGR);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, out, cv::COLOR_BGRA2BGR);
  } else {
    out = image.clone();
  }
  auto poly = [&out](const std::array<cv::Point2f, 4>& c, const cv::Scalar& colour) {
    for (int i = 0; i < 4; ++i) cv::line(out, c[i], c[(i + 1) % 4], colour, 1, cv::LINE_AA);
  };
  for (const auto& q : quads) poly(q.corners, kRejected);
  for (const auto& d : detections.markers) {
    poly(d.corners, kDecoded);
    cv::circle(out, d.corners[0], 2, kLabel, cv::FILLED);
    const std::string label = std::to_string(d.robot) + "/" + std::to_string(d.face);
    cv::putText(out, label, d.corners[0] + cv::Point2f(0, -4), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                kLabel, 1, cv::LINE_AA);
  }
  for (const auto& r : robots) {
    const vision::RigidPose& p = r.pose.pose;
    const Eigen::Vector3d o = p.t;
    if (o.z() <= 0.0) continue;
    auto px = [&K](const Eigen::Vector3d& x) {
      const Eigen::Vector3d m = K * x;
      return cv::Point2d(m.x() / m.z(), m.y() / m.z());
    };
    const std::array<cv::Scalar, 3> colours = {cv::Scalar(0, 0, 255), cv::Scalar(0, 255, 0),
                                               cv::Scalar(255, 0, 0)};
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3d e = o + kAxisLength * p.R.col(a);
      if (e.z() > 0.0) cv::line(out, px(o), px(e), colours[a], 2, cv::LINE_AA);
    }
    char text[96];
    std::snprintf(text, sizeof text, "robot %d  l=%.3f m  a=%.1f  t=%.1f", r.robot, r.vars.ell,
                  r.vars.alpha * 57.29577951308232, r.vars.theta * 57.29577951308232);
    cv::putText(out, text, px(o) + cv::Point2d(6, 14), cv::FONT_HERSHEY_SIMPLEX, 0.4, kLabel, 1,
                cv::LINE_AA);
  }
  return out;
}

}  // namespace visform::tools
