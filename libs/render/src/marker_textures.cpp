#include "marker_textures.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "visform/markers/codebook.hpp"
#include "visform/markers/face_image.hpp"

namespace visform::render::detail {

namespace {
constexpr int kInitialLayers = 64;
}  // namespace

MarkerTextures::MarkerTextures(markers::Family family, int pxPerCell) : family_(family) {
  // Texture cells are square; the quad stretches them to the face's aspect.
  if (family == markers::Family::Visform) {
    const markers::CodeLayout& layout = markers::Codebook::standard().layout();
    size_ = {layout.totalCols() * pxPerCell, layout.totalRows() * pxPerCell};
  } else {
    const int cells = family == markers::Family::AprilTag36h11 ? 8 : 6;  // border + data
    size_ = {cells * pxPerCell, cells * pxPerCell};
  }
  for (int s = std::max(size_.width, size_.height); s > 1; s /= 2) ++levels_;
  allocate(kInitialLayers);
}

MarkerTextures::~MarkerTextures() {
  if (texture_ != 0) glDeleteTextures(1, &texture_);
}

void MarkerTextures::allocate(int capacity) {
  if (texture_ != 0) glDeleteTextures(1, &texture_);
  capacity_ = capacity;
  glGenTextures(1, &texture_);
  glBindTexture(GL_TEXTURE_2D_ARRAY, texture_);
  for (int level = 0; level < levels_; ++level) {
    glTexImage3D(GL_TEXTURE_2D_ARRAY, level, GL_R8, std::max(1, size_.width >> level),
                 std::max(1, size_.height >> level), capacity_, 0, GL_RED, GL_UNSIGNED_BYTE,
                 nullptr);
  }
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAX_LEVEL, levels_ - 1);
  // Mipmapped trilinear: distant markers average to grey instead of aliasing.
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  for (int layer = 0; layer < static_cast<int>(mips_.size()); ++layer) upload(layer);
}

void MarkerTextures::upload(int layer) {
  glBindTexture(GL_TEXTURE_2D_ARRAY, texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  const auto& levels = mips_[static_cast<std::size_t>(layer)];
  for (int level = 0; level < levels_; ++level) {
    const cv::Mat& m = levels[static_cast<std::size_t>(level)];
    glTexSubImage3D(GL_TEXTURE_2D_ARRAY, level, 0, 0, layer, m.cols, m.rows, 1, GL_RED,
                    GL_UNSIGNED_BYTE, m.data);
  }
}

int MarkerTextures::layerOf(const MarkerKey& key) {
  auto it = layers_.find(key);
  if (it != layers_.end()) return it->second;
  const int layer = static_cast<int>(mips_.size());
  std::vector<cv::Mat> levels;
  levels.push_back(markers::renderMarker(family_, key.robot, key.face, size_));
  for (int level = 1; level < levels_; ++level) {
    cv::Mat m;
    cv::resize(levels.front(), m,
               cv::Size(std::max(1, size_.width >> level), std::max(1, size_.height >> level)), 0,
               0, cv::INTER_AREA);
    levels.push_back(m);
  }
  mips_.push_back(std::move(levels));
  layers_.emplace(key, layer);
  if (layer >= capacity_) {
    allocate(2 * capacity_);  // uploads every layer, the new one included
  } else {
    upload(layer);
  }
  return layer;
}

}  // namespace visform::render::detail
