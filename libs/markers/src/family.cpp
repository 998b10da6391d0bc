#include "visform/markers/family.hpp"

#include <array>
#include <string>

#include "visform/core/error.hpp"
#include "visform/markers/codebook.hpp"

namespace visform::markers {

namespace {

constexpr int kTag36h11Ids = 587;  // apriltag 3 tag36h11 ncodes
constexpr int kAruco4x4Ids = 50;   // DICT_4X4_50
constexpr int kRearFirstSide = 2;
constexpr int kRearSides = 5;

}  // namespace

FamilyInfo familyInfo(Family family) {
  switch (family) {
    case Family::Visform: {
      const Codebook& book = Codebook::standard();
      return {book.robotCapacity() * book.spec().faces_per_robot, 0, book.spec().faces_per_robot};
    }
    case Family::AprilTag36h11:
      return {kTag36h11Ids / kOctagonSides * kOctagonSides, 0, kOctagonSides};
    case Family::Aruco4x4_50:
      return {kAruco4x4Ids, kRearFirstSide, kRearSides};
  }
  throw core::Error("familyInfo: unknown family");
}

std::string_view familyName(Family family) {
  switch (family) {
    case Family::Visform:
      return "visform";
    case Family::AprilTag36h11:
      return "tag36h11";
    case Family::Aruco4x4_50:
      return "aruco4x4_50";
  }
  return "unknown";
}

Family parseFamily(std::string_view name) {
  for (Family f : {Family::Visform, Family::AprilTag36h11, Family::Aruco4x4_50}) {
    if (name == familyName(f)) return f;
  }
  throw core::InputError("unknown marker family '" + std::string(name) +
                         "' (valid: visform, tag36h11, aruco4x4_50)");
}

std::optional<int> tagId(Family family, int robot, int face) {
  const FamilyInfo info = familyInfo(family);
  if (robot < 0 || face < info.first_face || face >= info.first_face + info.face_count) {
    return std::nullopt;
  }
  const int id = robot * info.face_count + (face - info.first_face);
  if (id >= info.capacity) return std::nullopt;
  return id;
}

std::optional<FaceId> faceFromTagId(Family family, int id) {
  const FamilyInfo info = familyInfo(family);
  if (id < 0 || id >= info.capacity) return std::nullopt;
  return FaceId{id / info.face_count, info.first_face + id % info.face_count};
}

Eigen::Vector2d markerSize(Family family, const OctagonGeometry& g) {
  if (family == Family::Visform) return {g.face_width, g.face_height};
  return {g.face_width, g.face_width};
}

std::array<Eigen::Vector2d, 4> markerCorners2d(Family family, const OctagonGeometry& g) {
  const Eigen::Vector2d s = 0.5 * markerSize(family, g);
  return {Eigen::Vector2d(-s.x(), s.y()), Eigen::Vector2d(s.x(), s.y()),
          Eigen::Vector2d(s.x(), -s.y()), Eigen::Vector2d(-s.x(), -s.y())};
}

std::array<Eigen::Vector3d, 4> markerCorners(Family family, const OctagonGeometry& g, int side) {
  const FaceFrame f = faceFrame(g, side);
  const auto uv = markerCorners2d(family, g);
  std::array<Eigen::Vector3d, 4> out;
  for (int i = 0; i < 4; ++i) out[i] = f.toRobot(uv[i].x(), uv[i].y());
  return out;
}

}  // namespace visform::markers
