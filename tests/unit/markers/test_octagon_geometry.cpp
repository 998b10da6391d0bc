#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "visform/core/angles.hpp"
#include "visform/core/error.hpp"
#include "visform/markers/octagon_geometry.hpp"

namespace visform::markers {
namespace {

TEST(OctagonGeometry, DefaultsAreValidAndRegular) {
  const OctagonGeometry g;
  EXPECT_NO_THROW(g.validate());
  EXPECT_NEAR(g.sideLength(), 2.0 * 0.22 * std::tan(core::kPi / 8), 1e-12);
  EXPECT_LE(g.face_width, g.sideLength());
  EXPECT_GT(g.cellHeight(), g.cellWidth());  // cells taller than wide (§4.2.5)
  EXPECT_EQ(g.faces, (std::vector<int>{2, 3, 4, 5, 6}));
}

TEST(OctagonGeometry, FacesLieOnTheirSidePlanesFacingOut) {
  const OctagonGeometry g;
  const Eigen::Vector3d axis(g.centre_x, 0.0, 0.0);
  for (int side = 0; side < kOctagonSides; ++side) {
    const FaceFrame f = faceFrame(g, side);
    EXPECT_NEAR(f.normal.dot(f.right.cross(f.up)), 1.0, 1e-12);
    EXPECT_NEAR(std::atan2(f.normal.y(), f.normal.x()), core::wrapAngle(side * core::kPi / 4),
                1e-12);
    for (const auto& p : faceCorners(g, side)) {
      EXPECT_NEAR((p - axis).dot(f.normal), g.apothem, 1e-12);
    }
    for (const auto& p : cellCentres(g, side)) {
      EXPECT_NEAR((p - axis).dot(f.normal), g.apothem, 1e-12);
    }
  }
}

TEST(OctagonGeometry, RearFaceCornersInImageOrderSeenFromBehind) {
  const OctagonGeometry g;
  const auto c = faceCorners(g, 4);  // viewer behind the robot looks along +x: its left is +y
  EXPECT_NEAR(c[0].x(), g.centre_x - g.apothem, 1e-12);
  EXPECT_GT(c[0].y(), 0.0);  // top-left
  EXPECT_LT(c[1].y(), 0.0);  // top-right
  EXPECT_LT(c[2].y(), 0.0);  // bottom-right
  EXPECT_GT(c[3].y(), 0.0);  // bottom-left
  EXPECT_NEAR(c[0].z(), g.face_bottom + g.face_height, 1e-12);
  EXPECT_NEAR(c[2].z(), g.face_bottom, 1e-12);
  EXPECT_NEAR((c[1] - c[0]).norm(), g.face_width, 1e-12);
  EXPECT_NEAR((c[3] - c[0]).norm(), g.face_height, 1e-12);
}

TEST(OctagonGeometry, AdjacentMarkersDoNotOverlap) {
  const OctagonGeometry g;
  // The right edge of side 3 and the left edge of side 4 stay apart by the two
  // white margins, measured along the octagon's perimeter.
  const auto a = faceCorners(g, 3);
  const auto b = faceCorners(g, 4);
  const double gap = (a[1] - b[0]).norm();
  EXPECT_GT(gap, 0.0);
  const double margin = 0.5 * (g.sideLength() - g.face_width);
  // Chord across the 135° vertex between two points `margin` from it.
  EXPECT_NEAR(gap, 2.0 * margin * std::sin(3.0 * core::kPi / 8.0), 1e-9);
}

TEST(OctagonGeometry, CellCentresFollowBitOrder) {
  const OctagonGeometry g;
  const auto cells = cellCentres2d(g);
  ASSERT_EQ(cells.size(), 20U);
  EXPECT_NEAR(cells[1].x() - cells[0].x(), g.cellWidth(), 1e-12);   // along a row: right
  EXPECT_NEAR(cells[0].y() - cells[4].y(), g.cellHeight(), 1e-12);  // next row: down
  EXPECT_NEAR(cells[0].x(), -0.5 * g.face_width + 1.5 * g.cellWidth(), 1e-12);
  EXPECT_NEAR(cells[19].y(), -0.5 * g.face_height + 1.5 * g.cellHeight(), 1e-12);
  // Symmetric about the face centre.
  EXPECT_NEAR((cells[0] + cells[19]).norm(), 0.0, 1e-12);
}

TEST(OctagonGeometry, DefaultsSuitA640x480SixtyDegreeCameraFrom03To4m) {
  const OctagonGeometry g;
  const double fx = 320.0 / std::tan(core::deg2rad(30.0));
  EXPECT_GE(g.cellWidth() * fx / 4.0, 3.0);  // px per cell at 4 m
  // At 0.3 m with the camera at the face centre height the whole face fits.
  const double halfViewHeight = 0.3 * 240.0 / fx;
  EXPECT_LT(0.5 * g.face_height, halfViewHeight);
  const double halfViewWidth = 0.3 * 320.0 / fx;
  EXPECT_LT(0.5 * g.face_width, halfViewWidth);
}

TEST(OctagonGeometry, ValidateNamesTheBadField) {
  OctagonGeometry g;
  g.face_width = 0.5;
  try {
    g.validate();
    FAIL() << "no throw";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("face_width"), std::string::npos);
  }
  OctagonGeometry h;
  h.faces = {4, 4};
  EXPECT_THROW(h.validate(), core::InputError);
  h.faces = {8};
  EXPECT_THROW(h.validate(), core::InputError);
  EXPECT_THROW(faceFrame(OctagonGeometry{}, -1), core::InputError);
}

}  // namespace
}  // namespace visform::markers
