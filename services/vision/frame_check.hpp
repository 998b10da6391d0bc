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

// A frame's readout window in the camera's whole frame, as on the world's pan
// state of its tick (sensor_msgs RegionOfInterest: all zeros = whole).
struct FrameWindow {
  std::uint32_t x = 0, y = 0, width = 0, height = 0;
  bool whole() const { return width == 0 && height == 0; }
};

// Empty when a width x height frame can be placed in the camera's
// full_width x full_height frame; otherwise why not. `window`: its tick's
// window, nullptr when that state did not come: then a frame smaller than the
// whole one cannot be placed (its window is unknown). A frame of a whole
// window may be of any size (a camera of another resolution: its CameraInfo
// says how to read it).
inline std::string windowProblem(std::uint32_t width, std::uint32_t height,
                                 const FrameWindow* window, std::uint32_t full_width,
                                 std::uint32_t full_height) {
  const auto size = [](std::uint64_t w, std::uint64_t h) {
    return std::to_string(w) + "x" + std::to_string(h);
  };
  if (window == nullptr) {
    if (width < full_width || height < full_height)
      return size(width, height) + ", smaller than the camera's " + size(full_width, full_height) +
             ", without its tick's pan state: its window is unknown";
    return {};
  }
  if (window->whole()) return {};
  if (width != window->width || height != window->height)
    return size(width, height) + " but its window is " + size(window->width, window->height);
  if (std::uint64_t{window->x} + window->width > full_width ||
      std::uint64_t{window->y} + window->height > full_height)
    return "window " + size(window->width, window->height) + " at (" + std::to_string(window->x) +
           ", " + std::to_string(window->y) + ") outside the camera's " +
           size(full_width, full_height);
  return {};
}

}  // namespace visform::vision_service
