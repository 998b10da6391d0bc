#include "visform/vision/threshold.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "visform/core/error.hpp"

namespace visform::vision {

const char* toString(ThresholdMethod m) {
  switch (m) {
    case ThresholdMethod::ModifiedOtsu:
      return "modified_otsu";
    case ThresholdMethod::GlobalOtsu:
      return "otsu";
    case ThresholdMethod::Adaptive:
      return "adaptive";
  }
  return "?";
}

OtsuResult otsu(const Histogram& h) {
  OtsuResult r;
  double total = 0.0, sum = 0.0;
  for (int i = 0; i < 256; ++i) {
    total += h[i];
    sum += static_cast<double>(i) * h[i];
  }
  r.count = static_cast<std::uint64_t>(total);
  if (total <= 0.0) return r;
  double w1 = 0.0, s1 = 0.0, best = -1.0;
  for (int j = 0; j < 255; ++j) {
    w1 += h[j];
    s1 += static_cast<double>(j) * h[j];
    const double w2 = total - w1;
    if (w1 <= 0.0 || w2 <= 0.0) continue;
    const double m1 = s1 / w1;
    const double m2 = (sum - s1) / w2;
    const double sb = w1 * w2 * (m1 - m2) * (m1 - m2) / total;  // sigma_B^2(j)
    if (sb > best) {
      best = sb;
      r.threshold = j;
      r.dark_mean = m1;
      r.bright_mean = m2;
    }
  }
  if (best < 0.0) {  // a single grey level
    for (int i = 0; i < 256; ++i) {
      if (h[i] > 0) r.threshold = i, r.dark_mean = r.bright_mean = i;
    }
  }
  return r;
}

Thresholder::Thresholder(const ThresholdConfig& config) : config_(config) {
  if (config_.histogram_step < 1)
    throw core::InputError("ThresholdConfig.histogram_step must be >= 1");
  if (config_.adaptive_block_size < 3 || config_.adaptive_block_size % 2 == 0) {
    throw core::InputError("ThresholdConfig.adaptive_block_size must be odd and >= 3");
  }
}

const cv::Mat& Thresholder::apply(const cv::Mat& gray) {
  CV_Assert(gray.type() == CV_8UC1);
  switch (config_.method) {
    case ThresholdMethod::GlobalOtsu:
      cv::threshold(gray, binary_, 0, 255, cv::THRESH_BINARY_INV | cv::THRESH_OTSU);
      break;
    case ThresholdMethod::Adaptive:
      cv::adaptiveThreshold(gray, binary_, 255, cv::ADAPTIVE_THRESH_MEAN_C, cv::THRESH_BINARY_INV,
                            config_.adaptive_block_size, config_.adaptive_c);
      break;
    case ThresholdMethod::ModifiedOtsu:
      modifiedOtsu(gray);
      break;
  }
  return binary_;
}

void Thresholder::modifiedOtsu(const cv::Mat& gray) {
  // Histograms of a 6x6 grid of sub-cells in one pass; every region of the
  // method is a 2x2 block of them: the 9 disjoint regions (3x3 grid) and
  // the 4 overlapping regions of the same size centred on the grid's inner
  // vertices (each overlaps four disjoint regions by a quarter).
  for (auto& h : hist_) h.fill(0);
  const int rows = gray.rows, cols = gray.cols;
  const int step = config_.histogram_step;
  std::array<int, 7> xs{};
  for (int i = 0; i <= 6; ++i) xs[i] = i * cols / 6;
  for (int y = 0; y < rows; y += step) {
    const int sr = std::min(5, 6 * y / rows);
    const std::uint8_t* p = gray.ptr<std::uint8_t>(y);
    for (int sc = 0; sc < 6; ++sc) {
      Histogram& h = hist_[6 * sr + sc];
      const int x0 = xs[sc] + ((xs[sc] % step) ? step - xs[sc] % step : 0);
      for (int x = x0; x < xs[sc + 1]; x += step) ++h[p[x]];
    }
  }
  Histogram global{};
  for (const auto& h : hist_) {
    for (int i = 0; i < 256; ++i) global[i] += h[i];
  }
  const OtsuResult g = otsu(global);
  auto block = [this](int r0, int c0) {
    Histogram h{};
    for (int dr = 0; dr < 2; ++dr) {
      for (int dc = 0; dc < 2; ++dc) {
        const Histogram& c = hist_[6 * (r0 + dr) + c0 + dc];
        for (int i = 0; i < 256; ++i) h[i] += c[i];
      }
    }
    return otsu(h);
  };

  // Each region's vote: its Otsu threshold when it shows two classes.
  auto vote = [this](const OtsuResult& r, double& sum, int& n) {
    if (r.count > 0 && r.bright_mean - r.dark_mean >= config_.min_region_contrast) {
      sum += r.threshold;
      ++n;
    }
  };
  std::array<OtsuResult, 9> disjoint;
  for (int k = 0; k < 9; ++k) disjoint[k] = block(2 * (k / 3), 2 * (k % 3));
  std::array<OtsuResult, 4> overlap;
  for (int k = 0; k < 4; ++k) overlap[k] = block(1 + 2 * (k / 2), 1 + 2 * (k % 2));
  for (int gy = 0; gy < 3; ++gy) {
    for (int gx = 0; gx < 3; ++gx) {
      double sum = 0.0;
      int n = 0;
      vote(disjoint[3 * gy + gx], sum, n);
      for (int oy = 0; oy < 2; ++oy) {
        for (int ox = 0; ox < 2; ++ox) {
          if (gy - oy >= 0 && gy - oy <= 1 && gx - ox >= 0 && gx - ox <= 1) {
            vote(overlap[2 * oy + ox], sum, n);
          }
        }
      }
      cellThresholds_[3 * gy + gx] = n > 0 ? sum / n : -1.0;
    }
  }
  // Cells with no vote (plain floor, sky) take the mean of the voting cells,
  // or the global Otsu threshold when nothing in the image votes; their own
  // Otsu split would cut the background's texture in two.
  double sumVotes = 0.0;
  int votes = 0;
  for (const double t : cellThresholds_) {
    if (t >= 0.0) sumVotes += t, ++votes;
  }
  for (double& t : cellThresholds_) {
    if (t < 0.0) t = votes > 0 ? sumVotes / votes : g.threshold;
  }
  // Per-pixel threshold: bilinear between cell centres (cv::resize maps the
  // 3x3 grid's sample centres onto the cells' centres), then dark = I <= T.
  const cv::Mat grid(3, 3, CV_64F, cellThresholds_.data());
  cv::Mat grid8;
  grid.convertTo(grid8, CV_8U);
  cv::resize(grid8, thresholdMap_, gray.size(), 0, 0, cv::INTER_LINEAR);
  cv::compare(gray, thresholdMap_, binary_, cv::CMP_LE);
}

}  // namespace visform::vision
