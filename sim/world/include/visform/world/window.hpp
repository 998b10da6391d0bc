#pragma once
// A camera's readout window (area of interest): the part of the image a
// camera reads out and sends, as sensor_msgs/CameraInfo's roi. All zeros is
// the whole image.

#include <cstdint>

namespace visform::world {

struct Window {
  std::uint32_t x = 0, y = 0;  // top-left corner [px]
  std::uint32_t width = 0, height = 0;
  bool whole() const { return width == 0 || height == 0; }
  bool operator==(const Window&) const = default;
};

// `w` clipped to a width x height image; the whole image (all zeros) when `w`
// is all zeros, misses the image or covers all of it.
Window clipWindow(const Window& w, int width, int height);

}  // namespace visform::world
