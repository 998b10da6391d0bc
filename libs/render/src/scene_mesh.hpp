#pragma once
// Triangles of a Scene for one camera: floor, robot bodies, octagon panels and
// marker quads, in world coordinates relative to `origin` (the camera
// position, to keep float precision far from the world origin).

#include <Eigen/Core>
#include <compare>
#include <functional>
#include <vector>

#include "visform/markers/family.hpp"
#include "visform/render/renderer.hpp"
#include "visform/render/scene.hpp"

namespace visform::render::detail {

// Colours are already shaded: Lambert with kLightDir and kAmbient.
// uv[2] is the marker texture array layer.
struct Vertex {
  float pos[3];
  float uv[3];
  float colour[3];
};

struct MarkerKey {
  markers::Family family;
  int robot;
  int face;
  auto operator<=>(const MarkerKey&) const = default;
};

enum class DrawKind { Plain, Floor, Marker };

struct Draw {
  DrawKind kind = DrawKind::Plain;
  int first = 0;
  int count = 0;
  markers::Family family = markers::Family::Visform;  // for DrawKind::Marker
};

struct Mesh {
  std::vector<Vertex> vertices;
  std::vector<Draw> draws;  // plain first, then floor, then one per marker family
};

// Texture array layer of a marker (allocating it if new).
using LayerOf = std::function<int(const MarkerKey&)>;

Mesh buildMesh(const Scene& scene, const CameraSpec& camera, const Eigen::Vector3d& origin,
               const LayerOf& layerOf);

}  // namespace visform::render::detail
