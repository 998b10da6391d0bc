#include <gtest/gtest.h>

#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

extern "C" {
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
}

#include "visform/core/error.hpp"
#include "visform/markers/face_image.hpp"

namespace visform::markers {
namespace {

TEST(FaceImage, CellsMatchTheCodebookBits) {
  const OctagonGeometry g;
  const Codebook& book = Codebook::standard();
  for (int robot : {0, 5, 39}) {
    for (int face : g.faces) {
      const cv::Mat img = renderFace(robot, face, 10, g);
      ASSERT_EQ(img.type(), CV_8UC1);
      EXPECT_EQ(img.cols, 60);
      EXPECT_NEAR(img.rows, 60.0 * g.face_height / g.face_width, 0.5);
      const double cw = img.cols / 6.0;
      const double ch = img.rows / 7.0;
      std::vector<int> cells;
      for (int r = 0; r < 5; ++r) {
        for (int c = 0; c < 4; ++c) {
          cells.push_back(img.at<std::uint8_t>(int((r + 1.5) * ch), int((c + 1.5) * cw)) < 128);
        }
      }
      EXPECT_EQ(packBits(cells, g.layout), book.bits(robot, face));
      // Border black all round.
      EXPECT_EQ(cv::countNonZero(img.row(0)), 0);
      EXPECT_EQ(cv::countNonZero(img.col(img.cols - 1)), 0);
    }
  }
}

TEST(FaceImage, AnySizeKeepsTheCode) {
  const Codebook& book = Codebook::standard();
  const cv::Mat img = codeImage(book.bits(3, 4), book.layout(), cv::Size(137, 211));
  EXPECT_EQ(img.size(), cv::Size(137, 211));
  EXPECT_EQ(img.at<std::uint8_t>(0, 0), 0);
  const cv::Mat img2 = codeImage(book.bits(3, 4), book.layout(), cv::Size(6, 7));
  // Each cell's centre pixel in the odd-sized image equals the one-pixel-per-cell image.
  for (int r = 0; r < 7; ++r) {
    for (int c = 0; c < 6; ++c) {
      EXPECT_EQ(img.at<std::uint8_t>(int((r + 0.5) * 211 / 7), int((c + 0.5) * 137 / 6)),
                img2.at<std::uint8_t>(r, c));
    }
  }
}

TEST(Family, IdMappingRoundTrips) {
  for (Family f : {Family::Visform, Family::AprilTag36h11, Family::Aruco4x4_50}) {
    const FamilyInfo info = familyInfo(f);
    EXPECT_EQ(parseFamily(familyName(f)), f);
    for (int id = 0; id < info.capacity; ++id) {
      const auto rf = faceFromTagId(f, id);
      ASSERT_TRUE(rf.has_value());
      EXPECT_EQ(tagId(f, rf->robot, rf->face), id);
    }
    EXPECT_FALSE(faceFromTagId(f, info.capacity).has_value());
  }
  EXPECT_GE(familyInfo(Family::Visform).robotCapacity(), 40);
  EXPECT_EQ(familyInfo(Family::AprilTag36h11).robotCapacity(), 73);
  EXPECT_EQ(familyInfo(Family::Aruco4x4_50).robotCapacity(), 10);
  EXPECT_FALSE(tagId(Family::Aruco4x4_50, 0, 0).has_value());  // front face: no ArUco id
  EXPECT_EQ(tagId(Family::Aruco4x4_50, 1, 2), 5);
  EXPECT_THROW(parseFamily("qr"), core::InputError);
}

TEST(Family, SquareTagsShareTheFaceWidth) {
  const OctagonGeometry g;
  EXPECT_EQ(markerSize(Family::AprilTag36h11, g), Eigen::Vector2d(g.face_width, g.face_width));
  EXPECT_EQ(markerSize(Family::Visform, g), Eigen::Vector2d(g.face_width, g.face_height));
  const auto c = markerCorners(Family::Aruco4x4_50, g, 4);
  EXPECT_NEAR((c[0] - c[3]).norm(), g.face_width, 1e-12);
  EXPECT_NEAR(0.5 * (c[0].z() + c[3].z()), g.faceCentreHeight(), 1e-12);
}

// A family's own detector reads our rendering of it.
cv::Mat withQuietZone(const cv::Mat& m, int pad) {
  cv::Mat out;
  cv::copyMakeBorder(m, out, pad, pad, pad, pad, cv::BORDER_CONSTANT, cv::Scalar(255));
  return out;
}

TEST(Family, AprilTagDetectorReadsRenderedTags) {
  apriltag_family_t* fam = tag36h11_create();
  apriltag_detector_t* td = apriltag_detector_create();
  apriltag_detector_add_family(td, fam);
  for (auto [robot, face] : {std::pair{0, 4}, std::pair{12, 2}, std::pair{72, 7}}) {
    cv::Mat img = withQuietZone(renderMarker(Family::AprilTag36h11, robot, face, {160, 160}), 40);
    image_u8_t im{img.cols, img.rows, static_cast<int32_t>(img.step), img.data};
    zarray_t* dets = apriltag_detector_detect(td, &im);
    ASSERT_EQ(zarray_size(dets), 1);
    apriltag_detection_t* det = nullptr;
    zarray_get(dets, 0, &det);
    EXPECT_EQ(faceFromTagId(Family::AprilTag36h11, det->id), (FaceId{robot, face}));
    apriltag_detections_destroy(dets);
  }
  apriltag_detector_destroy(td);
  tag36h11_destroy(fam);
}

TEST(Family, ArucoDetectorReadsRenderedTags) {
  const auto dict = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  for (auto [robot, face] : {std::pair{0, 2}, std::pair{9, 6}}) {
    cv::Mat img = withQuietZone(renderMarker(Family::Aruco4x4_50, robot, face, {120, 120}), 30);
    std::vector<std::vector<cv::Point2f>> corners;
    std::vector<int> ids;
    cv::aruco::detectMarkers(img, dict, corners, ids);
    ASSERT_EQ(ids.size(), 1U);
    EXPECT_EQ(faceFromTagId(Family::Aruco4x4_50, ids[0]), (FaceId{robot, face}));
  }
  EXPECT_THROW(renderMarker(Family::Aruco4x4_50, 0, 0, {60, 60}), core::InputError);
}

}  // namespace
}  // namespace visform::markers
