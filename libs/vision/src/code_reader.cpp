#include "visform/vision/code_reader.hpp"

#include <algorithm>
#include <cmath>

#include "visform/vision/cross_ratio.hpp"

namespace visform::vision {

double sampleBilinear(const cv::Mat& gray, double x, double y) {
  x = std::clamp(x, 0.0, gray.cols - 1.001);
  y = std::clamp(y, 0.0, gray.rows - 1.001);
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const double fx = x - x0, fy = y - y0;
  const std::uint8_t* r0 = gray.ptr<std::uint8_t>(y0) + x0;
  const std::uint8_t* r1 = gray.ptr<std::uint8_t>(y0 + 1) + x0;
  return (1 - fy) * ((1 - fx) * r0[0] + fx * r0[1]) + fy * ((1 - fx) * r1[0] + fx * r1[1]);
}

CodeReader::CodeReader(const markers::Codebook& codebook, const CodeReaderConfig& config)
    : codebook_(codebook), config_(config) {}

std::optional<CodeRead> CodeReader::read(const cv::Mat& gray, const Quad& quad,
                                         ReadFailure* failure) {
  auto fail = [failure](ReadFailure f) {
    if (failure) *failure = f;
    return std::nullopt;
  };
  if (failure) *failure = ReadFailure::None;
  const markers::CodeLayout& L = codebook_.layout();
  const int tc = L.totalCols(), tr = L.totalRows();
  auto P = [&](int i) { return Eigen::Vector2d(quad.corners[i].x, quad.corners[i].y); };
  const Eigen::Vector2d nw = P(0), ne = P(1), se = P(2), sw = P(3);
  // Projected cell size from the shortest edges.
  const double minW = std::min((ne - nw).norm(), (se - sw).norm()) / tc;
  const double minH = std::min((sw - nw).norm(), (se - ne).norm()) / tr;
  if (minW < config_.min_cell_px || minH < config_.min_cell_px) return fail(ReadFailure::TooSmall);
  const double width = 0.5 * ((ne - nw).norm() + (se - sw).norm());
  const double height = 0.5 * ((sw - nw).norm() + (se - ne).norm());
  if (width / height < config_.min_aspect_ratio * config_.marker_aspect) {
    return fail(ReadFailure::Grazing);
  }

  const CrossRatioGrid grid(nw, ne, se, sw);
  const int ns = std::max(1, config_.samples_per_axis);
  // Average of the samples around cell (c, r) in total-grid cell units.
  auto cellMean = [&](double c, double r) {
    double sum = 0.0;
    for (int i = 0; i < ns; ++i) {
      for (int j = 0; j < ns; ++j) {
        const double du = ns == 1 ? 0.0 : config_.sample_spread * ((i + 0.5) / ns - 0.5);
        const double dv = ns == 1 ? 0.0 : config_.sample_spread * ((j + 0.5) / ns - 0.5);
        const Eigen::Vector2d q = grid.map((c + 0.5 + du) / tc, (r + 0.5 + dv) / tr);
        sum += sampleBilinear(gray, q.x(), q.y());
      }
    }
    return sum / (ns * ns);
  };

  border_.clear();
  for (int c = 0; c < tc; ++c) {
    for (int r = 0; r < tr; ++r) {
      const bool isBorder =
          c < L.border || r < L.border || c >= tc - L.border || r >= tr - L.border;
      if (isBorder) border_.push_back(cellMean(c, r));
    }
  }
  // The white panel just outside the black edge, at every edge cell.
  outside_.clear();
  const double off = config_.quiet_zone_offset;
  for (int c = 0; c < tc; ++c) {
    for (const double b : {-off, tr + off}) {
      const Eigen::Vector2d q = grid.map((c + 0.5) / tc, b / tr);
      outside_.push_back(sampleBilinear(gray, q.x(), q.y()));
    }
  }
  for (int r = 0; r < tr; ++r) {
    for (const double a : {-off, tc + off}) {
      const Eigen::Vector2d q = grid.map(a / tc, (r + 0.5) / tr);
      outside_.push_back(sampleBilinear(gray, q.x(), q.y()));
    }
  }
  auto median = [](std::vector<double>& v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  CodeRead out;
  out.black = median(border_);
  out.white = median(outside_);
  out.contrast = out.white - out.black;
  if (out.contrast < config_.min_contrast) return fail(ReadFailure::LowContrast);
  const double mid = 0.5 * (out.black + out.white);
  const auto dark =
      std::count_if(border_.begin(), border_.end(), [mid](double v) { return v < mid; });
  if (dark < config_.min_border_dark * static_cast<double>(border_.size())) {
    return fail(ReadFailure::NoBorder);
  }
  const auto bright =
      std::count_if(outside_.begin(), outside_.end(), [mid](double v) { return v > mid; });
  if (bright < config_.min_white_bright * static_cast<double>(outside_.size())) {
    return fail(ReadFailure::NoQuietZone);
  }

  out.margin = 1.0;
  for (int i = 0; i < L.bitCount(); ++i) {
    const int row = i / L.cols, col = i % L.cols;
    const double v = cellMean(col + L.border, row + L.border);
    if (v < mid) out.bits |= markers::Bits{1} << i;
    const double m = std::abs(v - mid) / (0.5 * out.contrast);
    out.margin = std::min(out.margin, m);
    if (m < config_.erasure_margin) ++out.erasures;
  }
  out.match = codebook_.match(out.bits);
  if (!out.match) return fail(ReadFailure::NoMatch);
  if (2 * out.match->distance + out.erasures >= codebook_.dmin())
    return fail(ReadFailure::Uncertain);
  if (config_.max_hamming >= 0 && out.match->distance > config_.max_hamming) {
    return fail(ReadFailure::Uncertain);
  }
  return out;
}

}  // namespace visform::vision
