#include "visform/world/window.hpp"

#include <algorithm>
#include <utility>

namespace visform::world {

Window clipWindow(const Window& w, int width, int height) {
  const auto clip = [](std::uint32_t lo, std::uint32_t len, int size) {
    const auto n = static_cast<std::uint64_t>(std::max(size, 0));
    const std::uint64_t a = std::min<std::uint64_t>(lo, n);
    const std::uint64_t b = std::min<std::uint64_t>(std::uint64_t{lo} + len, n);
    return std::pair<std::uint32_t, std::uint32_t>(static_cast<std::uint32_t>(a),
                                                   static_cast<std::uint32_t>(b - a));
  };
  const auto [x, cols] = clip(w.x, w.width, width);
  const auto [y, rows] = clip(w.y, w.height, height);
  if (cols == 0 || rows == 0 ||
      (cols == static_cast<std::uint32_t>(width) && rows == static_cast<std::uint32_t>(height)))
    return {};
  return {x, y, cols, rows};
}

}  // namespace visform::world
