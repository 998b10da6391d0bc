#include "floor_texture.hpp"

#include <opencv2/imgproc.hpp>

#include "visform/core/rng.hpp"

namespace visform::render {

namespace {
constexpr std::uint64_t kFloorSeed = 0xF1004;  // fixed: every run sees the same floor
constexpr int kJointPx = 2;
}  // namespace

cv::Mat floorTexture(int tiles, int pxPerTile) {
  core::Rng rng(kFloorSeed);
  const int n = tiles * pxPerTile;
  cv::Mat tex(n, n, CV_32FC1);
  for (int ty = 0; ty < tiles; ++ty) {
    for (int tx = 0; tx < tiles; ++tx) {
      const double base = rng.uniform(0.72, 0.95);
      tex(cv::Rect(tx * pxPerTile, ty * pxPerTile, pxPerTile, pxPerTile)).setTo(base);
    }
  }
  // Mottling: smoothed noise, wrapped so the texture tiles seamlessly.
  cv::Mat noise(n, n, CV_32FC1);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) noise.at<float>(y, x) = static_cast<float>(rng.normal(0.0, 0.12));
  }
  constexpr int kPad = 8;
  cv::Mat padded;
  cv::copyMakeBorder(noise, padded, kPad, kPad, kPad, kPad, cv::BORDER_WRAP);
  cv::GaussianBlur(padded, padded, cv::Size(0, 0), 2.0);
  tex += padded(cv::Rect(kPad, kPad, n, n));
  for (int t = 0; t < tiles; ++t) {  // joints on the tile edges
    tex(cv::Rect(0, t * pxPerTile, n, kJointPx)).setTo(0.45);
    tex(cv::Rect(t * pxPerTile, 0, kJointPx, n)).setTo(0.45);
  }
  cv::Mat out;
  tex.convertTo(out, CV_8UC1, 255.0);
  return out;
}

}  // namespace visform::render
