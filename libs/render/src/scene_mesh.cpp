#include "scene_mesh.hpp"

#include <cmath>

#include "visform/core/angles.hpp"
#include "visform/markers/octagon_geometry.hpp"

namespace visform::render::detail {

namespace {

const Eigen::Vector3d kLightDir = Eigen::Vector3d(0.35, 0.25, 1.0).normalized();
constexpr double kAmbient = 0.7;  // share of the light that does not depend on the face normal
const Eigen::Vector3d kPanelWhite(0.92, 0.92, 0.92);
const Eigen::Vector3d kStructureGrey(0.45, 0.45, 0.47);

class Builder {
 public:
  explicit Builder(const Eigen::Vector3d& origin) : origin_(origin) {}

  // Quad a-b-c-d (a convex loop in either direction) with uvs for a, b, c,
  // d, and outward normal n. Triangles are emitted counter-clockwise seen
  // from the side n points to, so back faces can be culled.
  void quad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
            const Eigen::Vector3d& d, const Eigen::Vector3d& colour, const Eigen::Vector3d& n,
            const std::array<Eigen::Vector2d, 4>& uv = noUv(), int layer = 0) {
    if ((b - a).cross(c - a).dot(n) >= 0.0) {
      push(a, uv[0], colour, n, layer);
      push(b, uv[1], colour, n, layer);
      push(c, uv[2], colour, n, layer);
      push(a, uv[0], colour, n, layer);
      push(c, uv[2], colour, n, layer);
      push(d, uv[3], colour, n, layer);
    } else {
      push(a, uv[0], colour, n, layer);
      push(c, uv[2], colour, n, layer);
      push(b, uv[1], colour, n, layer);
      push(a, uv[0], colour, n, layer);
      push(d, uv[3], colour, n, layer);
      push(c, uv[2], colour, n, layer);
    }
  }
  void triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                const Eigen::Vector3d& colour, const Eigen::Vector3d& n) {
    const bool ccw = (b - a).cross(c - a).dot(n) >= 0.0;
    push(a, Eigen::Vector2d::Zero(), colour, n);
    push(ccw ? b : c, Eigen::Vector2d::Zero(), colour, n);
    push(ccw ? c : b, Eigen::Vector2d::Zero(), colour, n);
  }
  int size() const { return static_cast<int>(vertices.size()); }

  std::vector<Vertex> vertices;

 private:
  static const std::array<Eigen::Vector2d, 4>& noUv() {
    static const std::array<Eigen::Vector2d, 4> zero{
        Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(),
        Eigen::Vector2d::Zero()};
    return zero;
  }
  void push(const Eigen::Vector3d& p, const Eigen::Vector2d& uv, const Eigen::Vector3d& colour,
            const Eigen::Vector3d& n, int layer = 0) {
    const Eigen::Vector3d q = p - origin_;
    const Eigen::Vector3d c = colour * (kAmbient + (1.0 - kAmbient) * std::abs(n.dot(kLightDir)));
    vertices.push_back(Vertex{{float(q.x()), float(q.y()), float(q.z())},
                              {float(uv.x()), float(uv.y()), float(layer)},
                              {float(c.x()), float(c.y()), float(c.z())}});
  }
  Eigen::Vector3d origin_;
};

void addBody(Builder& b, const Eigen::Isometry3d& T, const RobotBody& body) {
  const double x0 = body.centre_x - 0.5 * body.length;
  const double x1 = body.centre_x + 0.5 * body.length;
  const double y0 = -0.5 * body.width;
  const double y1 = 0.5 * body.width;
  const double z1 = body.height;
  auto P = [&](double x, double y, double z) {
    return Eigen::Vector3d(T * Eigen::Vector3d(x, y, z));
  };
  auto N = [&](double x, double y, double z) {
    return Eigen::Vector3d(T.linear() * Eigen::Vector3d(x, y, z));
  };
  const Eigen::Vector3d& c = body.colour;
  b.quad(P(x0, y0, z1), P(x1, y0, z1), P(x1, y1, z1), P(x0, y1, z1), c, N(0, 0, 1));  // top
  b.quad(P(x1, y0, 0), P(x1, y1, 0), P(x1, y1, z1), P(x1, y0, z1), c, N(1, 0, 0));    // front
  b.quad(P(x0, y0, 0), P(x0, y1, 0), P(x0, y1, z1), P(x0, y0, z1), c, N(-1, 0, 0));   // back
  b.quad(P(x0, y1, 0), P(x1, y1, 0), P(x1, y1, z1), P(x0, y1, z1), c, N(0, 1, 0));    // left
  b.quad(P(x0, y0, 0), P(x1, y0, 0), P(x1, y0, z1), P(x0, y0, z1), c, N(0, -1, 0));   // right
}

void addOctagon(Builder& b, const Eigen::Isometry3d& T, const SceneRobot& robot) {
  const markers::OctagonGeometry& g = robot.markers;
  const double panelBottom = g.face_bottom - g.panel_margin;
  const double panelTop = g.face_bottom + g.face_height + g.panel_margin;
  const double skirtBottom = std::min(robot.body.height, panelBottom);
  for (int side = 0; side < markers::kOctagonSides; ++side) {
    const auto pc = markers::panelCorners(g, side);  // TL, TR, BR, BL in the robot frame
    const markers::FaceFrame f = markers::faceFrame(g, side);
    const Eigen::Vector3d n = T.linear() * f.normal;
    b.quad(T * pc[0], T * pc[1], T * pc[2], T * pc[3], kPanelWhite, n);
    if (skirtBottom < panelBottom) {
      const Eigen::Vector3d down(0.0, 0.0, panelBottom - skirtBottom);
      b.quad(T * pc[3], T * pc[2], T * (pc[2] - down), T * (pc[3] - down), kStructureGrey, n);
    }
  }
  // Top cap: a fan over the octagon's vertices.
  const double r = g.apothem / std::cos(core::kPi / 8.0);
  const Eigen::Vector3d centre = T * Eigen::Vector3d(g.centre_x, 0.0, panelTop);
  const Eigen::Vector3d up = T.linear() * Eigen::Vector3d::UnitZ();
  for (int i = 0; i < markers::kOctagonSides; ++i) {
    const double a0 = (i - 0.5) * core::kPi / 4.0;
    const double a1 = (i + 0.5) * core::kPi / 4.0;
    const Eigen::Vector3d p0(g.centre_x + r * std::cos(a0), r * std::sin(a0), panelTop);
    const Eigen::Vector3d p1(g.centre_x + r * std::cos(a1), r * std::sin(a1), panelTop);
    b.triangle(centre, T * p0, T * p1, kStructureGrey, up);
  }
}

void addMarkers(Builder& b, const Eigen::Isometry3d& T, const SceneRobot& robot,
                const LayerOf& layerOf) {
  const std::array<Eigen::Vector2d, 4> kUv{Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0),
                                           Eigen::Vector2d(1, 1), Eigen::Vector2d(0, 1)};
  for (int side : robot.markers.faces) {
    if (!markers::tagId(robot.family, robot.id, side)) continue;  // the family has no id: blank
    const auto mc = markers::markerCorners(robot.family, robot.markers, side);
    const Eigen::Vector3d n = T.linear() * markers::faceFrame(robot.markers, side).normal;
    const int layer = layerOf(MarkerKey{robot.family, robot.id, side});
    b.quad(T * mc[0], T * mc[1], T * mc[2], T * mc[3], kPanelWhite, n, kUv, layer);
  }
}

}  // namespace

Mesh buildMesh(const Scene& scene, const CameraSpec& camera, const Eigen::Vector3d& origin,
               const LayerOf& layerOf) {
  Builder b(origin);
  Mesh mesh;
  for (const SceneRobot& robot : scene.robots) {
    if (camera.hide_robot && *camera.hide_robot == robot.id) continue;
    const Eigen::Isometry3d T = robotToWorld(robot.pose);
    addBody(b, T, robot.body);
    addOctagon(b, T, robot);
  }
  mesh.draws.push_back(Draw{DrawKind::Plain, 0, b.size(), markers::Family::Visform});
  if (scene.floor.visible) {
    const double e = scene.floor.extent;
    const double period = scene.floor.tile_size;  // uv in tiles (the floor shader)
    const double cx = origin.x();
    const double cy = origin.y();
    std::array<Eigen::Vector3d, 4> p{
        Eigen::Vector3d(cx - e, cy - e, 0), Eigen::Vector3d(cx + e, cy - e, 0),
        Eigen::Vector3d(cx + e, cy + e, 0), Eigen::Vector3d(cx - e, cy + e, 0)};
    std::array<Eigen::Vector2d, 4> uv;
    for (int i = 0; i < 4; ++i) uv[i] = Eigen::Vector2d(p[i].x() / period, p[i].y() / period);
    Draw d{DrawKind::Floor, b.size(), 0, markers::Family::Visform};
    b.quad(p[0], p[1], p[2], p[3], scene.floor.colour, Eigen::Vector3d::UnitZ(), uv);
    d.count = b.size() - d.first;
    mesh.draws.push_back(d);
  }
  for (markers::Family family :
       {markers::Family::Visform, markers::Family::AprilTag36h11, markers::Family::Aruco4x4_50}) {
    Draw d{DrawKind::Marker, b.size(), 0, family};
    for (const SceneRobot& robot : scene.robots) {
      if (robot.family != family || (camera.hide_robot && *camera.hide_robot == robot.id)) continue;
      addMarkers(b, robotToWorld(robot.pose), robot, layerOf);
    }
    d.count = b.size() - d.first;
    if (d.count > 0) mesh.draws.push_back(d);
  }
  mesh.vertices = std::move(b.vertices);
  return mesh;
}

}  // namespace visform::render::detail
