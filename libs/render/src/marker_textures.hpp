#pragma once
// Marker textures of one family in a GL_TEXTURE_2D_ARRAY, one layer per
// (robot, face), so all markers of a family are drawn with a single draw
// call: on llvmpipe every texture switch cost ~0.2 ms, 7 ms for 7 robots.
// Mipmaps are built on the CPU per layer (area averaging), so adding a marker
// never regenerates the others. Requires a current GL context.

#include <map>
#include <opencv2/core.hpp>
#include <vector>

#include "scene_mesh.hpp"

namespace visform::render::detail {

class MarkerTextures {
 public:
  MarkerTextures(markers::Family family, int pxPerCell);
  ~MarkerTextures();
  MarkerTextures(const MarkerTextures&) = delete;
  MarkerTextures& operator=(const MarkerTextures&) = delete;

  // Layer of (robot, face), uploading its image the first time.
  int layerOf(const MarkerKey& key);
  unsigned int texture() const { return texture_; }

 private:
  void allocate(int capacity);  // (re)creates the array and uploads every known layer
  void upload(int layer);

  markers::Family family_;
  cv::Size size_;
  int levels_ = 1;
  int capacity_ = 0;
  unsigned int texture_ = 0;
  std::map<MarkerKey, int> layers_;
  std::vector<std::vector<cv::Mat>> mips_;  // per layer, per level
};

}  // namespace visform::render::detail
