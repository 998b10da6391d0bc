#pragma once
// The truncated-octagon marker structure on a robot's back (§4.1, Fig. 4.1) and
// the code grid printed on each of its faces (§4.2.5, Fig. 4.8).
//
// This header is the single source of truth for where every marker corner and
// cell centre is on a robot: the renderer draws from it and the vision pose
// code uses the same points as its 3D model.
//
// Robot frame: x forward, y left, z up, origin on the floor under the axle
// centre. The octagon's sides are numbered 0..7 counter-clockwise seen from
// above; side i has outward normal at azimuth i·45° (0 = forward, 2 = left,
// 4 = rear, 6 = right). A face is named by its side index everywhere in
// visform (codebook, tag-id mapping, detections).

#include <Eigen/Core>
#include <array>
#include <vector>

namespace visform::markers {

inline constexpr int kOctagonSides = 8;

// The m×n code grid of §4.2.5: `cols` × `rows` data cells inside a black
// border `border` cells wide. Bit i of a code is cell (row i / cols,
// col i % cols), row 0 at the top and col 0 at the left as seen from the front
// of the face; a 1 bit is a filled (black) cell.
struct CodeLayout {
  int cols = 4;
  int rows = 5;
  int border = 1;

  int bitCount() const { return cols * rows; }
  int totalCols() const { return cols + 2 * border; }
  int totalRows() const { return rows + 2 * border; }
};

// Defaults: a 640×480 camera with 60° horizontal field of view (fx ≈ 554 px)
// sees a 4 m distant face's cells 3.2 px wide and 3.9 px tall, and a 0.3 m
// near face whole (0.196 m tall against a 0.26 m vertical view at 0.3 m) when
// the camera is mounted at faceCentreHeight().
struct OctagonGeometry {
  double face_width = 0.14;  // m, outer edge of the black border, horizontal
  double face_height =
      0.196;                 // m, outer edge of the black border, vertical (cells taller than wide)
  double apothem = 0.22;     // m, octagon centre to each side's plane
  double centre_x = -0.05;    // m, octagon axis position along robot x (behind the axle)
  double face_bottom = 0.18;  // m, height of the marker's bottom edge above the floor
  double panel_margin = 0.02;                 // m, white panel above and below the marker
  std::vector<int> faces = {2, 3, 4, 5, 6};  // sides that carry a marker: the 5 rear ones
  CodeLayout layout{};

  // Length of one octagon side: 2·apothem·tan(π/8).
  double sideLength() const;
  double faceCentreHeight() const { return face_bottom + 0.5 * face_height; }
  double cellWidth() const { return face_width / layout.totalCols(); }
  double cellHeight() const { return face_height / layout.totalRows(); }
  bool hasFace(int side) const;
  // Throws core::InputError naming the field when the geometry is impossible
  // (marker wider than a side, non-positive sizes, bad side index, ...).
  void validate() const;
};

// A face's plane in the robot frame. `right` and `up` are the face's axes as
// seen by a viewer in front of it; normal = right × up points out of the robot.
struct FaceFrame {
  Eigen::Vector3d centre;
  Eigen::Vector3d right;
  Eigen::Vector3d up;
  Eigen::Vector3d normal;

  // Point (u, v) of the face plane (metres, u right, v up, origin at the
  // marker centre) in the robot frame.
  Eigen::Vector3d toRobot(double u, double v) const { return centre + u * right + v * up; }
};

// Azimuth of side `side`'s outward normal in the robot frame: side·π/4.
double sideAzimuth(int side);

// Frame of the marker on side `side` (0..7); the centre is the marker centre.
FaceFrame faceFrame(const OctagonGeometry& g, int side);

// The marker's four outer corners in the robot frame, in image order as seen
// from the front: top-left, top-right, bottom-right, bottom-left (the order
// OpenCV's ArUco and solvePnP's IPPE_SQUARE use).
std::array<Eigen::Vector3d, 4> faceCorners(const OctagonGeometry& g, int side);

// The same corners in face-plane coordinates (u right, v up, metres).
std::array<Eigen::Vector2d, 4> faceCorners2d(const OctagonGeometry& g);

// Centres of the layout's data cells, index = bit index (row-major from the
// top-left), in face-plane coordinates (u, v).
std::vector<Eigen::Vector2d> cellCentres2d(const OctagonGeometry& g);

// The same cell centres in the robot frame.
std::vector<Eigen::Vector3d> cellCentres(const OctagonGeometry& g, int side);

// The white panel that carries the marker (full side length, marker height
// plus panel_margin above and below): corners in image order like faceCorners.
std::array<Eigen::Vector3d, 4> panelCorners(const OctagonGeometry& g, int side);

}  // namespace visform::markers
