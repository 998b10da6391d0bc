#include "visform/markers/face_image.hpp"

#include <cmath>
#include <memory>
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

extern "C" {
#include <apriltag/apriltag.h>
#include <apriltag/common/image_u8.h>
#include <apriltag/tag36h11.h>
}

#include "visform/core/error.hpp"

namespace visform::markers {

namespace {

// Resamples a cell grid (one pixel per cell) to `size`, each output pixel
// taking the cell under its centre.
cv::Mat sampleGrid(const cv::Mat& grid, cv::Size size) {
  if (size.width <= 0 || size.height <= 0) {
    throw core::InputError("marker image size must be positive");
  }
  cv::Mat out(size, CV_8UC1);
  for (int y = 0; y < size.height; ++y) {
    const int gy = std::min(grid.rows - 1, static_cast<int>((y + 0.5) * grid.rows / size.height));
    for (int x = 0; x < size.width; ++x) {
      const int gx = std::min(grid.cols - 1, static_cast<int>((x + 0.5) * grid.cols / size.width));
      out.at<std::uint8_t>(y, x) = grid.at<std::uint8_t>(gy, gx);
    }
  }
  return out;
}

// tag36h11 grid of 8×8 cells: black border plus 6×6 data, without the white ring.
cv::Mat aprilTagGrid(int id) {
  std::unique_ptr<apriltag_family_t, void (*)(apriltag_family_t*)> fam(tag36h11_create(),
                                                                       tag36h11_destroy);
  if (id < 0 || id >= static_cast<int>(fam->ncodes)) {
    throw core::InputError("tag36h11 id " + std::to_string(id) + " out of range");
  }
  std::unique_ptr<image_u8_t, void (*)(image_u8_t*)> img(apriltag_to_image(fam.get(), id),
                                                         image_u8_destroy);
  const int off = (fam->total_width - fam->width_at_border) / 2;
  const int w = fam->width_at_border;
  cv::Mat grid(w, w, CV_8UC1);
  for (int y = 0; y < w; ++y) {
    for (int x = 0; x < w; ++x) {
      grid.at<std::uint8_t>(y, x) = img->buf[(y + off) * img->stride + (x + off)];
    }
  }
  return grid;
}

// DICT_4X4_50 grid of 6×6 cells: black border plus 4×4 data.
cv::Mat arucoGrid(int id) {
  const cv::Ptr<cv::aruco::Dictionary> dict =
      cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  const int cells = dict->markerSize + 2;
  cv::Mat grid;
  cv::aruco::drawMarker(dict, id, cells, grid, 1);
  return grid;
}

}  // namespace

cv::Mat codeImage(Bits bits, const CodeLayout& layout, cv::Size size) {
  cv::Mat grid(layout.totalRows(), layout.totalCols(), CV_8UC1, cv::Scalar(0));
  for (int r = 0; r < layout.rows; ++r) {
    for (int c = 0; c < layout.cols; ++c) {
      const bool filled = (bits >> (r * layout.cols + c)) & 1U;
      grid.at<std::uint8_t>(layout.border + r, layout.border + c) = filled ? 0 : 255;
    }
  }
  return sampleGrid(grid, size);
}

cv::Mat renderFace(int robot, int face, int pxPerCell, const OctagonGeometry& g,
                   const Codebook& book) {
  if (pxPerCell <= 0) throw core::InputError("renderFace: pxPerCell must be positive");
  const int w = g.layout.totalCols() * pxPerCell;
  const int h = static_cast<int>(std::lround(w * g.face_height / g.face_width));
  return codeImage(book.bits(robot, face), book.layout(), cv::Size(w, h));
}

cv::Mat renderMarker(Family family, int robot, int face, cv::Size size, const Codebook& book) {
  if (family == Family::Visform) {
    return codeImage(book.bits(robot, face), book.layout(), size);
  }
  const std::optional<int> id = tagId(family, robot, face);
  if (!id) {
    throw core::InputError("family " + std::string(familyName(family)) + " has no id for robot " +
                           std::to_string(robot) + " face " + std::to_string(face));
  }
  return sampleGrid(family == Family::AprilTag36h11 ? aprilTagGrid(*id) : arucoGrid(*id), size);
}

cv::Size markerPixelSize(Family family, const OctagonGeometry& g, double pxPerMetre) {
  const Eigen::Vector2d s = markerSize(family, g) * pxPerMetre;
  return {static_cast<int>(std::lround(s.x())), static_cast<int>(std::lround(s.y()))};
}

}  // namespace visform::markers
