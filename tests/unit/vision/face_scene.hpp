#pragma once
// Synthetic images of marker faces placed by a pose in front of a pinhole
// camera (warpPerspective of the markers library's face image), with the
// exact image corners for checking detections.

#include <array>
#include <opencv2/imgproc.hpp>

#include "synthetic.hpp"
#include "visform/markers/face_image.hpp"
#include "visform/markers/octagon_geometry.hpp"

namespace visform::vision::testing {

struct PlacedFace {
  int robot = 0;
  int face = 0;
  std::array<cv::Point2f, 4> corners;  // true marker corners TL, TR, BR, BL
};

// Draws the code of (robot, face), marker size w x h metres with a white panel
// `margin` metres around it, at `pose` (face plane z = 0, u right, v down,
// centre at the origin) into `canvas`.
inline PlacedFace drawFace(cv::Mat& canvas, const Eigen::Matrix3d& K, const RigidPose& pose,
                           int robot, int face, double w = 0.14, double h = 0.196,
                           double margin = 0.02) {
  const auto& book = markers::Codebook::standard();
  const markers::CodeLayout& L = book.layout();
  const int pxCell = 24;
  const int W = L.totalCols() * pxCell, H = L.totalRows() * pxCell;
  const cv::Mat code = markers::codeImage(book.bits(robot, face), L, cv::Size(W, H));
  const int mx = static_cast<int>(std::round(margin / w * W)),
            my = static_cast<int>(std::round(margin / h * H));
  cv::Mat panel;
  cv::copyMakeBorder(code, panel, my, my, mx, mx, cv::BORDER_CONSTANT, cv::Scalar(255));
  const std::array<Eigen::Vector3d, 4> obj = {
      Eigen::Vector3d(-w / 2, -h / 2, 0), Eigen::Vector3d(w / 2, -h / 2, 0),
      Eigen::Vector3d(w / 2, h / 2, 0), Eigen::Vector3d(-w / 2, h / 2, 0)};
  const std::array<cv::Point2f, 4> src = {
      cv::Point2f(mx - 0.5f, my - 0.5f), cv::Point2f(mx + W - 0.5f, my - 0.5f),
      cv::Point2f(mx + W - 0.5f, my + H - 0.5f), cv::Point2f(mx - 0.5f, my + H - 0.5f)};
  PlacedFace out{robot, face, {}};
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d m = project(K, pose, obj[i]);
    out.corners[i] = cv::Point2f(static_cast<float>(m.x()), static_cast<float>(m.y()));
  }
  // Area-sampled like a camera pixel: warp at kSuper x resolution into the
  // face's bounding box, then average down (INTER_AREA) and blend with the
  // coverage. Hi-res pixel X maps to X' = kSuper * x + (kSuper - 1) / 2.
  constexpr int kSuper = 4;
  const cv::Mat Hp = cv::getPerspectiveTransform(src.data(), out.corners.data());
  std::vector<cv::Point2f> panelSrc = {{-0.5f, -0.5f},
                                       {panel.cols - 0.5f, -0.5f},
                                       {panel.cols - 0.5f, panel.rows - 0.5f},
                                       {-0.5f, panel.rows - 0.5f}};
  std::vector<cv::Point2f> panelDst;
  cv::perspectiveTransform(panelSrc, panelDst, Hp);
  cv::Rect box = cv::boundingRect(panelDst);
  box.x -= 2, box.y -= 2, box.width += 4, box.height += 4;
  box &= cv::Rect(0, 0, canvas.cols, canvas.rows);
  if (box.empty()) return out;
  cv::Mat S = (cv::Mat_<double>(3, 3) << kSuper, 0, (kSuper - 1) / 2.0 - kSuper * box.x, 0, kSuper,
               (kSuper - 1) / 2.0 - kSuper * box.y, 0, 0, 1);
  const cv::Mat Hs = S * Hp;
  cv::Mat hi, mask;
  const cv::Size hs(box.width * kSuper, box.height * kSuper);
  cv::warpPerspective(panel, hi, Hs, hs, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::warpPerspective(cv::Mat(panel.size(), CV_8UC1, cv::Scalar(255)), mask, Hs, hs,
                      cv::INTER_NEAREST, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::Mat lo, cov;
  cv::resize(hi, lo, box.size(), 0, 0, cv::INTER_AREA);
  cv::resize(mask, cov, box.size(), 0, 0, cv::INTER_AREA);
  cv::Mat roi = canvas(box);
  for (int y = 0; y < box.height; ++y) {
    for (int x = 0; x < box.width; ++x) {
      const double c = cov.at<std::uint8_t>(y, x) / 255.0;
      // lo holds the panel premultiplied by coverage (black outside).
      roi.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(
          roi.at<std::uint8_t>(y, x) * (1.0 - c) + lo.at<std::uint8_t>(y, x));
    }
  }
  return out;
}

inline cv::Mat background(core::Rng& rng, cv::Size size = {640, 480}) {
  cv::Mat img(size, CV_8UC1);
  const double base = rng.uniform(90, 170);
  cv::randn(img, cv::Scalar(base), cv::Scalar(12));
  cv::GaussianBlur(img, img, cv::Size(0, 0), 2.0);
  return img;
}

inline void addNoise(cv::Mat& img, core::Rng& rng, double sigma) {
  cv::Mat n(img.size(), CV_16SC1);
  cv::theRNG().state = rng.engine()();
  cv::randn(n, cv::Scalar(0), cv::Scalar(sigma));
  cv::Mat f;
  img.convertTo(f, CV_16SC1);
  f += n;
  f.convertTo(img, CV_8UC1);
}

}  // namespace visform::vision::testing
