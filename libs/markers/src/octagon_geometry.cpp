#include "visform/markers/octagon_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "visform/core/angles.hpp"
#include "visform/core/error.hpp"

namespace visform::markers {

namespace {

void require(bool ok, const std::string& field, const std::string& reason) {
  if (!ok) throw core::InputError("OctagonGeometry." + field + ": " + reason);
}

}  // namespace

double OctagonGeometry::sideLength() const { return 2.0 * apothem * std::tan(core::kPi / 8.0); }

bool OctagonGeometry::hasFace(int side) const {
  return std::find(faces.begin(), faces.end(), side) != faces.end();
}

void OctagonGeometry::validate() const {
  require(face_width > 0.0 && std::isfinite(face_width), "face_width", "must be positive");
  require(face_height > 0.0 && std::isfinite(face_height), "face_height", "must be positive");
  require(apothem > 0.0 && std::isfinite(apothem), "apothem", "must be positive");
  require(std::isfinite(centre_x), "centre_x", "must be finite");
  require(face_bottom >= 0.0 && std::isfinite(face_bottom), "face_bottom", "must be >= 0");
  require(panel_margin >= 0.0 && panel_margin <= face_bottom, "panel_margin",
          "must be >= 0 and not reach below the floor");
  require(face_width <= sideLength(), "face_width",
          "wider than an octagon side (" + std::to_string(sideLength()) + " m)");
  require(layout.cols > 0 && layout.rows > 0 && layout.bitCount() <= 32, "layout",
          "cols*rows must be in 1..32");
  require(layout.border >= 1, "layout.border", "must be at least one cell");
  require(!faces.empty(), "faces", "no face carries a marker");
  std::set<int> seen;
  for (int side : faces) {
    require(side >= 0 && side < kOctagonSides, "faces", "side index outside 0..7");
    require(seen.insert(side).second, "faces", "side listed twice");
  }
}

double sideAzimuth(int side) { return side * core::kPi / 4.0; }

FaceFrame faceFrame(const OctagonGeometry& g, int side) {
  if (side < 0 || side >= kOctagonSides) {
    throw core::InputError("faceFrame: side " + std::to_string(side) + " outside 0..7");
  }
  const double phi = sideAzimuth(side);
  const double c = std::cos(phi);
  const double s = std::sin(phi);
  FaceFrame f;
  f.normal = {c, s, 0.0};
  f.right = {-s, c, 0.0};  // viewer looks along -normal; right = (-normal) × z
  f.up = {0.0, 0.0, 1.0};
  f.centre = {g.centre_x + g.apothem * c, g.apothem * s, g.faceCentreHeight()};
  return f;
}

std::array<Eigen::Vector2d, 4> faceCorners2d(const OctagonGeometry& g) {
  const double hw = 0.5 * g.face_width;
  const double hh = 0.5 * g.face_height;
  return {Eigen::Vector2d(-hw, hh), Eigen::Vector2d(hw, hh), Eigen::Vector2d(hw, -hh),
          Eigen::Vector2d(-hw, -hh)};
}

std::array<Eigen::Vector3d, 4> faceCorners(const OctagonGeometry& g, int side) {
  const FaceFrame f = faceFrame(g, side);
  const auto uv = faceCorners2d(g);
  std::array<Eigen::Vector3d, 4> out;
  for (int i = 0; i < 4; ++i) out[i] = f.toRobot(uv[i].x(), uv[i].y());
  return out;
}

std::vector<Eigen::Vector2d> cellCentres2d(const OctagonGeometry& g) {
  const CodeLayout& L = g.layout;
  const double cw = g.cellWidth();
  const double ch = g.cellHeight();
  std::vector<Eigen::Vector2d> out;
  out.reserve(L.bitCount());
  for (int r = 0; r < L.rows; ++r) {
    for (int c = 0; c < L.cols; ++c) {
      out.emplace_back(-0.5 * g.face_width + (L.border + c + 0.5) * cw,
                       0.5 * g.face_height - (L.border + r + 0.5) * ch);
    }
  }
  return out;
}

std::vector<Eigen::Vector3d> cellCentres(const OctagonGeometry& g, int side) {
  const FaceFrame f = faceFrame(g, side);
  std::vector<Eigen::Vector3d> out;
  for (const auto& uv : cellCentres2d(g)) out.push_back(f.toRobot(uv.x(), uv.y()));
  return out;
}

std::array<Eigen::Vector3d, 4> panelCorners(const OctagonGeometry& g, int side) {
  const FaceFrame f = faceFrame(g, side);
  const double hw = 0.5 * g.sideLength();
  const double hh = 0.5 * g.face_height + g.panel_margin;
  return {f.toRobot(-hw, hh), f.toRobot(hw, hh), f.toRobot(hw, -hh), f.toRobot(-hw, -hh)};
}

}  // namespace visform::markers
