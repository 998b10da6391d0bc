#include "visform/vision/quad_detector.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "visform/core/angles.hpp"
#include "visform/vision/code_reader.hpp"

namespace visform::vision {

QuadDetector::QuadDetector(const QuadConfig& config) : config_(config) {}

std::array<cv::Point2f, 4> orderCorners(const std::array<cv::Point2f, 4>& c) {
  cv::Point2f m(0, 0);
  for (const auto& p : c) m += p * 0.25f;
  std::array<std::pair<double, cv::Point2f>, 4> a;
  for (int i = 0; i < 4; ++i) a[i] = {std::atan2(c[i].y - m.y, c[i].x - m.x), c[i]};
  std::sort(a.begin(), a.end(), [](const auto& l, const auto& r) { return l.first < r.first; });
  // Start at the corner nearest -135 degrees (up-left).
  int start = 0;
  double best = 1e9;
  for (int i = 0; i < 4; ++i) {
    const double d = std::abs(core::angleDiff(a[i].first, -0.75 * core::kPi));
    if (d < best) best = d, start = i;
  }
  std::array<cv::Point2f, 4> out;
  for (int i = 0; i < 4; ++i) out[i] = a[(start + i) % 4].second;
  return out;
}

namespace {

double interiorAngleDeg(const cv::Point2f& prev, const cv::Point2f& p, const cv::Point2f& next) {
  const cv::Point2f a = prev - p, b = next - p;
  const double c = (a.x * b.x + a.y * b.y) / (std::hypot(a.x, a.y) * std::hypot(b.x, b.y) + 1e-12);
  return std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / core::kPi;
}

}  // namespace

bool refineByEdges(const cv::Mat& gray, Quad& q) {
  constexpr double kStep = 0.25;  // px along the normal
  cv::Point2f centre(0, 0);
  for (const auto& c : q.corners) centre += c * 0.25f;
  std::array<Eigen::Vector3d, 4> lines;  // homogeneous lines of the four sides
  std::vector<Eigen::Vector2d> pts;
  std::array<double, 64> profile{};
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d a(q.corners[i].x, q.corners[i].y);
    const Eigen::Vector2d b(q.corners[(i + 1) % 4].x, q.corners[(i + 1) % 4].y);
    const Eigen::Vector2d dir = (b - a).normalized();
    Eigen::Vector2d n(-dir.y(), dir.x());
    if (n.dot(0.5 * (a + b) - Eigen::Vector2d(centre.x, centre.y)) < 0) n = -n;  // outward
    const double len = (b - a).norm();
    const int samples = std::clamp(static_cast<int>(len / 2.0), 4, 24);
    // Inside reach limited so the profile stays in the black border (about
    // one cell; a cell is at least len/7 here), outside reach into the panel.
    const double inside = std::clamp(len / 14.0, 1.0, 3.0);
    const double outside = 3.0;
    const int steps = static_cast<int>((inside + outside) / kStep) + 1;
    pts.clear();
    for (int k = 0; k < samples; ++k) {
      const double t = 0.12 + 0.76 * (k + 0.5) / samples;
      const Eigen::Vector2d p = a + t * (b - a);
      double lo = 255.0, hi = 0.0;
      for (int j = 0; j < steps; ++j) {
        const Eigen::Vector2d s = p + n * (-inside + j * kStep);
        profile[j] = sampleBilinear(gray, s.x(), s.y());
        lo = std::min(lo, profile[j]);
        hi = std::max(hi, profile[j]);
      }
      if (hi - lo < 20.0) continue;
      const double level = 0.5 * (lo + hi);
      for (int j = 1; j < steps; ++j) {
        if (profile[j - 1] < level && profile[j] >= level) {
          const double f = (level - profile[j - 1]) / (profile[j] - profile[j - 1]);
          pts.push_back(p + n * (-inside + (j - 1 + f) * kStep));
          break;
        }
      }
    }
    if (pts.size() < 3) return false;
    // Total least squares line through the edge points.
    Eigen::Vector2d m = Eigen::Vector2d::Zero();
    for (const auto& p : pts) m += p;
    m /= static_cast<double>(pts.size());
    Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
    for (const auto& p : pts) C += (p - m) * (p - m).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(C);
    const Eigen::Vector2d normal = es.eigenvectors().col(0);
    lines[i] = Eigen::Vector3d(normal.x(), normal.y(), -normal.dot(m));
  }
  std::array<cv::Point2f, 4> refined;
  for (int i = 0; i < 4; ++i) {
    // Corner i is where side i-1 (into it) meets side i (out of it).
    const Eigen::Vector3d c = lines[(i + 3) % 4].cross(lines[i]);
    if (std::abs(c.z()) < 1e-12) return false;
    refined[i] = cv::Point2f(static_cast<float>(c.x() / c.z()), static_cast<float>(c.y() / c.z()));
    if (cv::norm(refined[i] - q.corners[i]) > 4.0) return false;
  }
  q.corners = refined;
  return true;
}

const std::vector<Quad>& QuadDetector::detect(const cv::Mat& binary, const cv::Mat& gray,
                                              cv::Point offset) {
  quads_.clear();
  contours_.clear();
  // Outer boundaries of every dark component, also of those lying in a hole
  // of another (a marker's white panel inside a dark background region):
  // the two-level hierarchy's top level.
  cv::findContours(binary, contours_, hierarchy_, cv::RETR_CCOMP, cv::CHAIN_APPROX_SIMPLE, offset);
  contourCount_ = static_cast<int>(contours_.size());
  const double maxArea = config_.max_area_fraction * gray.rows * gray.cols;
  // The region's edges (the image's without an offset).
  const float x0 = static_cast<float>(offset.x), y0 = static_cast<float>(offset.y);
  const float x1 = static_cast<float>(offset.x + binary.cols - 1);
  const float y1 = static_cast<float>(offset.y + binary.rows - 1);
  for (std::size_t ci = 0; ci < contours_.size(); ++ci) {
    const auto& contour = contours_[ci];
    if (hierarchy_[ci][3] >= 0) continue;  // a hole boundary
    if (contour.size() < 4) continue;
    // Cheap rejections first: bounding box size, then perimeter and area.
    const cv::Rect box = cv::boundingRect(contour);
    if (2.0 * (box.width + box.height) < config_.min_perimeter) continue;
    if (static_cast<double>(box.area()) > maxArea) continue;
    const double area = std::abs(cv::contourArea(contour));
    if (area < 0.02 * box.area()) continue;
    const double eps =
        std::max(config_.min_poly_epsilon, config_.poly_epsilon * cv::arcLength(contour, true));
    cv::approxPolyDP(contour, poly_, eps, true);
    if (poly_.size() != 4 || !cv::isContourConvex(poly_)) continue;
    Quad q;
    q.area = area;
    for (int i = 0; i < 4; ++i) q.corners[i] = cv::Point2f(poly_[i]);
    bool ok = true;
    double minSide = 1e9, maxSide = 0.0;
    for (int i = 0; i < 4 && ok; ++i) {
      const cv::Point2f& p = q.corners[i];
      if (p.x < x0 + config_.border_margin_px || p.y < y0 + config_.border_margin_px ||
          p.x > x1 - config_.border_margin_px || p.y > y1 - config_.border_margin_px) {
        ok = false;
      }
      const double ang = interiorAngleDeg(q.corners[(i + 3) % 4], p, q.corners[(i + 1) % 4]);
      if (ang < config_.min_corner_angle_deg || ang > 180.0 - config_.min_corner_angle_deg) ok = false;
      const cv::Point2f e = q.corners[(i + 1) % 4] - p;
      const double len = std::hypot(e.x, e.y);
      minSide = std::min(minSide, len);
      maxSide = std::max(maxSide, len);
    }
    if (!ok || minSide < config_.min_side_px || minSide < config_.min_side_ratio * maxSide) continue;
    q.corners = orderCorners(q.corners);
    if (config_.refine_corners && !refineByEdges(gray, q)) {
      // Fallback: the window stays well inside the shortest side.
      const int half = std::clamp(static_cast<int>(minSide / 6.0), 2, 5);
      refine_.assign(q.corners.begin(), q.corners.end());
      cv::cornerSubPix(gray, refine_, cv::Size(half, half), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 12, 0.01));
      for (int i = 0; i < 4; ++i) {
        const cv::Point2f d = refine_[i] - q.corners[i];
        if (std::hypot(d.x, d.y) < half + 1.0) q.corners[i] = refine_[i];
      }
    }
    quads_.push_back(q);
  }
  return quads_;
}

}  // namespace visform::vision
