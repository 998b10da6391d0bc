#pragma once
// The floor's tile texture: not uniform, so the floor has visible structure
// (and a detector must cope with it), fixed by a constant seed.

#include <opencv2/core.hpp>

namespace visform::render {

// tiles × tiles floor tiles of slightly different greys with dark joints and
// mottled noise, mono8, tileable (GL_REPEAT).
cv::Mat floorTexture(int tiles, int pxPerTile = 64);

}  // namespace visform::render
