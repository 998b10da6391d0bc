#include "png_dpi.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "visform/core/error.hpp"

namespace visform::tools {

namespace {

constexpr double kMetresPerInch = 0.0254;
constexpr std::size_t kSignatureBytes = 8;
constexpr std::size_t kIhdrChunkBytes = 4 + 4 + 13 + 4;  // length, type, data, CRC

// CRC-32 of the PNG specification (ISO 3309 polynomial, reflected).
std::uint32_t crc32(const std::uint8_t* data, std::size_t n) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1U) ? 0xEDB88320U ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFU;
  for (std::size_t i = 0; i < n; ++i) c = table[(c ^ data[i]) & 0xFFU] ^ (c >> 8);
  return c ^ 0xFFFFFFFFU;
}

void putBigEndian(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<std::uint8_t>(v >> s));
}

}  // namespace

void writePngWithDpi(const std::string& path, const cv::Mat& img, double dpi) {
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", img, png) || png.size() < kSignatureBytes + kIhdrChunkBytes) {
    throw core::Error(path + ": PNG encoding failed");
  }
  const auto ppm = static_cast<std::uint32_t>(std::lround(dpi / kMetresPerInch));
  std::vector<std::uint8_t> chunk;
  putBigEndian(chunk, 9);  // data length
  const std::size_t typeStart = chunk.size();
  for (char ch : {'p', 'H', 'Y', 's'}) chunk.push_back(static_cast<std::uint8_t>(ch));
  putBigEndian(chunk, ppm);  // pixels per unit, x
  putBigEndian(chunk, ppm);  // pixels per unit, y
  chunk.push_back(1);        // unit: metre
  putBigEndian(chunk, crc32(chunk.data() + typeStart, chunk.size() - typeStart));
  png.insert(png.begin() + static_cast<std::ptrdiff_t>(kSignatureBytes + kIhdrChunkBytes),
             chunk.begin(), chunk.end());
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  if (!out) throw core::Error(path + ": cannot write file");
}

}  // namespace visform::tools
