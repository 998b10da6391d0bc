// The renderer's faces read back by each family's own decoder: visform codes
// through markers::cellCentres + project (the conventions the vision library
// relies on), AprilTag by apriltag 3, ArUco by OpenCV.

#include <gtest/gtest.h>

#include <opencv2/aruco.hpp>

extern "C" {
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
}

#include "render_fixture.hpp"
#include "visform/markers/codebook.hpp"
#include "visform/markers/octagon_geometry.hpp"

namespace visform::render {
namespace {

using testing::pixelOf;
using testing::RenderTest;

TEST_F(RenderTest, VisformCodesReadBackAtTheirCellCentres) {
  const CameraSpec cam = camera();
  for (auto [x, y, yaw] :
       {std::tuple{1.0, 0.0, 0.0}, std::tuple{2.0, 0.3, 0.5}, std::tuple{3.5, -0.4, -0.3}}) {
    SceneRobot r = robotAt(7, x, y, yaw);
    Scene s;
    s.robots = {r};
    const cv::Mat img = renderer->render(s, cam);
    for (int side : {3, 4, 5}) {
      const markers::FaceFrame f = markers::faceFrame(r.markers, side);
      const Eigen::Vector3d toCamera =
          (robotToWorld(r.pose).inverse() * cam.world_from_camera.translation()) - f.centre;
      if (toCamera.normalized().dot(f.normal) < 0.5) continue;  // too oblique to read
      std::vector<int> cells;
      for (const auto& c : markers::cellCentres(r.markers, side)) {
        const Eigen::Vector2d uv = pixelOf(cam, r, c);
        cells.push_back(img.at<std::uint8_t>(int(std::lround(uv.y())), int(std::lround(uv.x()))) <
                        100);
      }
      const auto m =
          markers::Codebook::standard().match(markers::packBits(cells, r.markers.layout));
      ASSERT_TRUE(m.has_value()) << "side " << side << " at x=" << x;
      EXPECT_EQ(m->robot, 7);
      EXPECT_EQ(m->face, side);
      EXPECT_EQ(m->distance, 0);
    }
  }
}

TEST_F(RenderTest, AprilTagFacesDecodeWithApriltag) {
  Scene s;
  s.robots = {robotAt(3, 1.3, 0.0, 0.0)};
  s.robots[0].family = markers::Family::AprilTag36h11;
  const cv::Mat img = renderer->render(s, camera());
  apriltag_family_t* fam = tag36h11_create();
  apriltag_detector_t* td = apriltag_detector_create();
  apriltag_detector_add_family(td, fam);
  cv::Mat buf = img.clone();
  image_u8_t im{buf.cols, buf.rows, static_cast<int32_t>(buf.step), buf.data};
  zarray_t* dets = apriltag_detector_detect(td, &im);
  std::set<int> faces;
  for (int i = 0; i < zarray_size(dets); ++i) {
    apriltag_detection_t* det = nullptr;
    zarray_get(dets, i, &det);
    const auto rf = markers::faceFromTagId(markers::Family::AprilTag36h11, det->id);
    ASSERT_TRUE(rf.has_value());
    EXPECT_EQ(rf->robot, 3);
    faces.insert(rf->face);
  }
  EXPECT_TRUE(faces.count(4) == 1) << zarray_size(dets) << " detections";
  apriltag_detections_destroy(dets);
  apriltag_detector_destroy(td);
  tag36h11_destroy(fam);
}

TEST_F(RenderTest, ArucoFacesDecodeWithOpenCv) {
  Scene s;
  s.robots = {robotAt(4, 1.3, 0.1, 0.3)};
  s.robots[0].family = markers::Family::Aruco4x4_50;
  const CameraSpec cam = camera();
  const cv::Mat img = renderer->render(s, cam);
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::aruco::detectMarkers(img, cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50), corners,
                           ids);
  bool sawRear = false;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const auto rf = markers::faceFromTagId(markers::Family::Aruco4x4_50, ids[i]);
    ASSERT_TRUE(rf.has_value());
    EXPECT_EQ(rf->robot, 4);
    if (rf->face != 4) continue;
    sawRear = true;
    // ArUco's corner order is ours: top-left, top-right, bottom-right, bottom-left.
    const auto mc = markers::markerCorners(markers::Family::Aruco4x4_50, s.robots[0].markers, 4);
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d uv = pixelOf(cam, s.robots[0], mc[static_cast<std::size_t>(k)]);
      EXPECT_NEAR(corners[i][static_cast<std::size_t>(k)].x, uv.x(), 1.5);
      EXPECT_NEAR(corners[i][static_cast<std::size_t>(k)].y, uv.y(), 1.5);
    }
  }
  EXPECT_TRUE(sawRear);
}

}  // namespace
}  // namespace visform::render
