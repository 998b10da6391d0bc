#pragma once
// Contour extraction and selection (§4.2.4): external contours of the dark
// regions (Suzuki–Abe, cv::findContours), kept when they have four strong
// corners; corners refined to sub-pixel accuracy on the grey image.

#include <array>
#include <opencv2/core.hpp>
#include <vector>

namespace visform::vision {

// A candidate marker outline: corners in image order top-left, top-right,
// bottom-right, bottom-left (pixel centres at integer coordinates).
struct Quad {
  std::array<cv::Point2f, 4> corners;
  double area = 0.0;  // px^2
};

struct QuadConfig {
  double min_perimeter = 28.0;     // px; smaller outlines cannot carry a readable code
  double max_area_fraction = 0.6;   // of the image
  double poly_epsilon = 0.03;      // approxPolyDP tolerance as a fraction of the perimeter
  double min_poly_epsilon = 1.0;    // px
  double min_corner_angle_deg = 30;  // interior angles in [min, 180 - min]
  double min_side_ratio = 0.12;     // shortest side / longest side (grazing views fail this)
  double min_side_px = 5.0;         // shortest side in pixels
  double border_margin_px = 1.0;    // corners this close to the image edge: cut off, rejected
  // Sub-pixel corners: each side's edge located along its normal at the
  // black/white mid level, a line fitted per side, corners = intersections
  // (cornerSubPix when an edge cannot be fitted).
  bool refine_corners = true;
};

class QuadDetector {
 public:
  explicit QuadDetector(const QuadConfig& config = {});

  // Quads in `binary` (255 = dark); `gray` is used for sub-pixel refinement.
  // `binary` may cover only a region of `gray` whose top-left corner is at
  // `offset`: quads come in `gray`'s coordinates, and a quad touching the
  // region's edge is cut off and rejected as one at the image's edge is.
  // max_area_fraction is of `gray`. The returned vector is reused by the next call.
  const std::vector<Quad>& detect(const cv::Mat& binary, const cv::Mat& gray,
                                  cv::Point offset = {});

  const QuadConfig& config() const { return config_; }
  int contourCount() const { return contourCount_; }

 private:
  QuadConfig config_;
  std::vector<std::vector<cv::Point>> contours_;
  std::vector<cv::Vec4i> hierarchy_;
  std::vector<cv::Point> poly_;
  std::vector<cv::Point2f> refine_;
  std::vector<Quad> quads_;
  int contourCount_ = 0;
};

// Refines a quad's corners on `gray` by edge-line fitting; false (quad
// unchanged) when a side has no clear edge.
bool refineByEdges(const cv::Mat& gray, Quad& q);

// Sorts four corners into top-left, top-right, bottom-right, bottom-left by
// their angle about the centroid (image y down; cameras do not roll, so the
// marker's top edge is the upper one).
std::array<cv::Point2f, 4> orderCorners(const std::array<cv::Point2f, 4>& c);

}  // namespace visform::vision
