#pragma once
// Marker families a face can wear, so the thesis' codes can be compared with
// AprilTag and ArUco on the same scenes, and the (robot, face) <-> id maps.
//
// Physical size: a visform code fills the whole face_width × face_height marker
// rectangle; an AprilTag or ArUco tag is a square whose black border's outer
// edge is face_width wide, centred on the same marker centre (the white panel
// around it is the tag's quiet zone).

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>

#include "visform/markers/octagon_geometry.hpp"

namespace visform::markers {

enum class Family {
  Visform,        // the §4.2.5 code grid with Codebook::standard()
  AprilTag36h11,  // apriltag 3 tag36h11 (587 ids)
  Aruco4x4_50,    // OpenCV aruco DICT_4X4_50 (50 ids)
};

struct FaceId {
  int robot = 0;
  int face = 0;  // octagon side 0..7
  bool operator==(const FaceId&) const = default;
};

// Which faces a family numbers and how many ids it has:
//   id = robot * face_count + (face - first_face),  first_face <= face < first_face + face_count.
// Visform and tag36h11 number all 8 sides (44 and 73 robots); DICT_4X4_50 only
// has room for the 5 rear sides 2..6 (10 robots).
struct FamilyInfo {
  int capacity = 0;  // ids usable by the mapping
  int first_face = 0;
  int face_count = 0;
  int robotCapacity() const { return capacity / face_count; }
};

FamilyInfo familyInfo(Family family);
std::string_view familyName(Family family);  // "visform", "tag36h11", "aruco4x4_50"
// Parses a familyName(); throws core::InputError listing the valid names.
Family parseFamily(std::string_view name);

// Tag id of (robot, face) in `family`; nullopt if the family has no id for it.
std::optional<int> tagId(Family family, int robot, int face);
// Inverse of tagId; nullopt for ids outside the mapping.
std::optional<FaceId> faceFromTagId(Family family, int id);

// Width and height (m) of the family's marker on a face: (face_width,
// face_height) for visform, (face_width, face_width) for the square tags.
Eigen::Vector2d markerSize(Family family, const OctagonGeometry& g);

// The marker's outer corners (black border edge) in face-plane coordinates
// (u right, v up), top-left, top-right, bottom-right, bottom-left.
std::array<Eigen::Vector2d, 4> markerCorners2d(Family family, const OctagonGeometry& g);
// The same corners in the robot frame.
std::array<Eigen::Vector3d, 4> markerCorners(Family family, const OctagonGeometry& g, int side);

}  // namespace visform::markers
