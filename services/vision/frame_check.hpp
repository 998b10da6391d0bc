#pragma once
// Whether a camera frame's header matches its bytes: a frame that does not
// (a foreign or broken publisher) must not be read out of bounds.

#include <cstddef>
#include <cstdint>
#include <string>

namespace visform::vision_service {

// Empty when the frame can be read as an image; otherwise why not.
inline std::string frameProblem(std::uint32_t width, std::uint32_t height, std::uint32_t step,
                                const std::string& encoding, std::size_t bytes) {
  int channels = 0;
  if (encoding == "mono8") channels = 1;
  if (encoding == "rgb8") channels = 3;
  if (channels == 0) return "encoding '" + encoding + "' (want mono8 or rgb8)";
  if (width == 0 || height == 0)
    return "empty (" + std::to_string(width) + "x" + std::to_string(height) + ")";
  if (width > 16384 || height > 16384)
    return "too large (" + std::to_string(width) + "x" + std::to_string(height) + ")";
  if (static_cast<std::uint64_t>(step) <
      static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(channels))
    return "step " + std::to_string(step) + " < width x channels " +
           std::to_string(width * channels);
  const std::uint64_t need = static_cast<std::uint64_t>(step) * height;
  if (bytes < need)
    return std::to_string(bytes) + " bytes, " + std::to_string(width) + "x" +
           std::to_string(height) + " with step " + std::to_string(step) + " needs " +
           std::to_string(need);
  return {};
}

}  // namespace visform::vision_service
