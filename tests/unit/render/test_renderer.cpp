#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "render_fixture.hpp"
#include "visform/markers/codebook.hpp"
#include "visform/markers/face_image.hpp"
#include "visform/markers/octagon_geometry.hpp"

namespace visform::render {
namespace {

using testing::pixelOf;
using testing::RenderTest;

// The external contour of the dark blob that contains `inside`.
std::vector<cv::Point> darkBlobAround(const cv::Mat& mono, const Eigen::Vector2d& inside) {
  cv::Mat bin;
  cv::threshold(mono, bin, 100, 255, cv::THRESH_BINARY_INV);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(bin, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  for (const auto& c : contours) {
    if (cv::pointPolygonTest(c, cv::Point2f(float(inside.x()), float(inside.y())), false) > 0) {
      return c;
    }
  }
  return {};
}

// Area centroid of a polygon.
Eigen::Vector2d centroid(const std::vector<cv::Point2f>& poly) {
  const cv::Moments m = cv::moments(poly);
  return {m.m10 / m.m00, m.m01 / m.m00};
}

// Renders one robot and checks the marker on `side` against K: corners
// (from the dark blob's polygon) within `cornerTol` px and area centroid
// within `centroidTol` px of where project() puts them.
void checkFaceProjection(Renderer& renderer, const SceneRobot& robot, int side, double cornerTol,
                         double centroidTol) {
  Scene scene;
  scene.floor.visible = false;
  scene.robots = {robot};
  const CameraSpec cam = RenderTest::camera();
  const cv::Mat img = renderer.render(scene, cam);
  const auto corners3 = markers::faceCorners(robot.markers, side);
  std::vector<cv::Point2f> expected;
  for (const auto& p : corners3) {
    const Eigen::Vector2d uv = pixelOf(cam, robot, p);
    expected.emplace_back(float(uv.x()), float(uv.y()));
  }
  const Eigen::Vector2d centre = centroid(expected);
  const auto blob =
      darkBlobAround(img, pixelOf(cam, robot,
                                  markers::faceFrame(robot.markers, side)
                                      .toRobot(0.0, 0.5 * robot.markers.face_height -
                                                        0.5 * robot.markers.cellHeight())));
  ASSERT_FALSE(blob.empty());
  // Pixel (i, j) is the unit square centred on (i, j): the blob's pixel
  // boundary is half a pixel outside its pixel centres.
  std::vector<cv::Point> filled;
  cv::Mat mask = cv::Mat::zeros(img.size(), CV_8UC1);
  cv::drawContours(mask, std::vector<std::vector<cv::Point>>{blob}, 0, cv::Scalar(255), cv::FILLED);
  const cv::Moments m = cv::moments(mask, true);
  const Eigen::Vector2d got(m.m10 / m.m00, m.m01 / m.m00);
  EXPECT_LT((got - centre).norm(), centroidTol)
      << "centroid " << got.transpose() << " vs " << centre.transpose();
  EXPECT_NEAR(m.m00, cv::contourArea(expected), 0.03 * cv::contourArea(expected));
  // Corners: intersections of lines fitted to the blob's four sides (the
  // contour runs through boundary pixel centres, half a pixel inside the edge
  // on average, so each line is moved out by 0.5 px).
  std::vector<cv::Point> approx;
  cv::approxPolyDP(blob, approx, 2.0, true);
  ASSERT_EQ(approx.size(), 4U);
  std::vector<Eigen::Vector3d> lines;  // a x + b y = c with (a, b) the outward normal
  for (std::size_t k = 0; k < 4; ++k) {
    const cv::Point a = approx[k];
    const cv::Point b = approx[(k + 1) % 4];
    const double len = std::hypot(double(b.x - a.x), double(b.y - a.y));
    std::vector<cv::Point2f> pts;
    for (const auto& p : blob) {
      // Points near segment a-b, away from its ends.
      const double t = ((p.x - a.x) * (b.x - a.x) + (p.y - a.y) * (b.y - a.y)) / (len * len);
      const double d = std::abs((p.x - a.x) * (b.y - a.y) - (p.y - a.y) * (b.x - a.x)) / len;
      if (t > 0.15 && t < 0.85 && d < 2.0) pts.emplace_back(float(p.x), float(p.y));
    }
    ASSERT_GE(pts.size(), 3U);
    cv::Vec4f l;
    cv::fitLine(pts, l, cv::DIST_L2, 0, 0.01, 0.01);
    Eigen::Vector2d n(l[1], -l[0]);
    const Eigen::Vector2d centreToLine = Eigen::Vector2d(l[2], l[3]) - got;
    if (n.dot(centreToLine) < 0) n = -n;
    lines.emplace_back(n.x(), n.y(), n.dot(Eigen::Vector2d(l[2], l[3])) + 0.5);
  }
  std::vector<Eigen::Vector2d> fitted;
  for (std::size_t k = 0; k < 4; ++k) {
    const Eigen::Vector3d& l1 = lines[(k + 3) % 4];
    const Eigen::Vector3d& l2 = lines[k];
    Eigen::Matrix2d A;
    A << l1.x(), l1.y(), l2.x(), l2.y();
    fitted.push_back(A.inverse() * Eigen::Vector2d(l1.z(), l2.z()));
  }
  for (const auto& e : expected) {
    double best = 1e9;
    for (const auto& f : fitted) best = std::min(best, (f - Eigen::Vector2d(e.x, e.y)).norm());
    EXPECT_LT(best, cornerTol) << "corner " << e;
  }
}

TEST_F(RenderTest, SquareOnFaceLandsWhereKSays) {
  checkFaceProjection(*renderer, robotAt(1, 1.0, 0.0), 4, 0.5, 0.3);  // seen: 0.19 px
}

TEST_F(RenderTest, ObliqueAndOffCentreFacesLandWhereKSays) {
  checkFaceProjection(*renderer, robotAt(1, 1.4, 0.3, 0.5), 4, 0.75, 0.4);  // seen: <= 0.46 px
  checkFaceProjection(*renderer, robotAt(2, 2.0, -0.5, -0.4), 3, 0.75, 0.4);
}

TEST_F(RenderTest, DepthBufferGivesCameraZ) {
  Scene s = plainScene();
  s.robots = {robotAt(1, 1.5, 0.0)};
  const CameraSpec cam = camera();
  renderer->render(s, cam);
  const cv::Mat depth = renderer->lastDepth();
  ASSERT_EQ(depth.type(), CV_32FC1);
  const markers::FaceFrame f = markers::faceFrame(s.robots[0].markers, 4);
  const Eigen::Vector3d centreWorld = robotToWorld(s.robots[0].pose) * f.centre;
  const Eigen::Vector2d uv = pixelOf(cam, s.robots[0], f.centre);
  const double z = (cam.world_from_camera.inverse() * centreWorld).z();
  EXPECT_NEAR(depth.at<float>(int(std::lround(uv.y())), int(std::lround(uv.x()))), z, 2e-3);
  EXPECT_TRUE(std::isinf(depth.at<float>(5, 5)));  // sky: nothing drawn
}

TEST_F(RenderTest, NearerRobotHidesFartherOne) {
  const CameraSpec cam = camera();
  const SceneRobot nearRobot = robotAt(1, 1.5, 0.0);
  const SceneRobot farRobot = robotAt(2, 3.0, 0.0);
  Scene both = plainScene();
  both.robots = {farRobot, nearRobot};
  const cv::Mat img = renderer->render(both, cam);
  const cv::Mat depth = renderer->lastDepth();
  Scene reversed = plainScene();
  reversed.robots = {nearRobot, farRobot};
  EXPECT_EQ(cv::norm(img, renderer->render(reversed, cam), cv::NORM_INF), 0.0);  // order-free
  Scene onlyNear = plainScene();
  onlyNear.robots = {nearRobot};
  EXPECT_EQ(cv::norm(img, renderer->render(onlyNear, cam), cv::NORM_INF), 0.0);  // far one hidden
  const Eigen::Vector2d farCentre =
      pixelOf(cam, farRobot, markers::faceFrame(farRobot.markers, 4).centre);
  const float z = depth.at<float>(int(std::lround(farCentre.y())), int(std::lround(farCentre.x())));
  EXPECT_LT(z, 1.5);  // the near robot's rear face (~1.25 m), not the far one (~2.75 m)
  Scene onlyFar = plainScene();
  onlyFar.robots = {farRobot};
  EXPECT_GT(cv::norm(img, renderer->render(onlyFar, cam), cv::NORM_L1), 1e4);
}

TEST_F(RenderTest, HiddenRobotIsNotDrawn) {
  Scene s = plainScene();
  s.robots = {robotAt(1, 1.5, 0.0)};
  CameraSpec cam = camera();
  const cv::Mat empty = renderer->render(plainScene(), cam);
  EXPECT_GT(cv::norm(renderer->render(s, cam), empty, cv::NORM_L1), 1e4);
  cam.hide_robot = 1;
  EXPECT_EQ(cv::norm(renderer->render(s, cam), empty, cv::NORM_INF), 0.0);
}

TEST_F(RenderTest, MonoIsTheGreenChannelOfRgb) {
  Scene s;  // with the tiled floor
  s.robots = {robotAt(1, 1.5, 0.2, 0.3), robotAt(2, 2.5, -0.5, -0.2)};
  const cv::Mat mono = renderer->render(s, camera(PixelFormat::Mono8));
  const cv::Mat rgb = renderer->render(s, camera(PixelFormat::Rgb8));
  ASSERT_EQ(mono.type(), CV_8UC1);
  ASSERT_EQ(rgb.type(), CV_8UC3);
  cv::Mat channels[3];
  cv::split(rgb, channels);
  EXPECT_EQ(cv::norm(mono, channels[1], cv::NORM_INF), 0.0);
  // R, G, B order: the floor is warm (more red than blue).
  const cv::Rect floorArea(0, 440, 640, 40);
  EXPECT_GT(cv::mean(channels[0](floorArea))[0], cv::mean(channels[2](floorArea))[0] + 10.0);
}

// renderInto writes into the caller's buffer (the world draws into its
// message's bytes) the very pixels render() returns, with effects applied
// in place; a buffer of the wrong size, type or layout is replaced.
TEST_F(RenderTest, RenderIntoFillsTheCallersBuffer) {
  Scene s;  // with the tiled floor
  s.robots = {robotAt(1, 1.5, 0.2, 0.3)};
  Effects fx;
  fx.noise_stddev = 3.0;
  fx.blur_sigma = 0.8;
  for (const PixelFormat format : {PixelFormat::Mono8, PixelFormat::Rgb8}) {
    const int channels = format == PixelFormat::Mono8 ? 1 : 3;
    core::Rng a(7), b(7);
    const cv::Mat expected = renderer->render(s, camera(format), fx, a);
    std::vector<std::uint8_t> bytes(640U * 480U * static_cast<unsigned>(channels), 0);
    cv::Mat into(480, 640, CV_8UC(channels), bytes.data());
    renderer->renderInto(s, camera(format), fx, b, into);
    EXPECT_EQ(into.data, bytes.data());
    EXPECT_EQ(cv::norm(expected, cv::Mat(480, 640, CV_8UC(channels), bytes.data()), cv::NORM_INF),
              0.0);
  }
  core::Rng c(7);
  cv::Mat small(10, 10, CV_8UC1, cv::Scalar(0));
  const std::uint8_t* before = small.data;
  renderer->renderInto(s, camera(), Effects{}, c, small);
  EXPECT_EQ(small.rows, 480);
  EXPECT_EQ(small.cols, 640);
  EXPECT_NE(small.data, before);
  cv::Mat wide(480, 700, CV_8UC1, cv::Scalar(0));
  cv::Mat strided = wide(cv::Rect(0, 0, 640, 480));  // right size, rows not packed
  renderer->renderInto(s, camera(), Effects{}, c, strided);
  EXPECT_TRUE(strided.isContinuous());
  EXPECT_EQ(cv::norm(strided, renderer->render(s, camera()), cv::NORM_INF), 0.0);
}

// A readout window is the whole frame's pixels at that place, exactly (rows
// are image rows, not GL's bottom-up ones); clipped to the image; the depth
// that follows is the window's.
TEST_F(RenderTest, AWindowIsTheWholeFramesPixelsThere) {
  Scene s;  // with the tiled floor
  s.robots = {robotAt(1, 1.5, 0.2, 0.3), robotAt(2, 2.5, -0.5, -0.2)};
  for (const PixelFormat format : {PixelFormat::Mono8, PixelFormat::Rgb8}) {
    CameraSpec cam = camera(format);
    const cv::Mat whole = renderer->render(s, cam);
    const cv::Mat wholeDepth = renderer->lastDepth();
    for (const cv::Rect w : {cv::Rect(40, 300, 200, 120), cv::Rect(500, 10, 300, 90)}) {
      cam.window = w;
      const cv::Mat part = renderer->render(s, cam);
      const cv::Rect in = w & cv::Rect(0, 0, 640, 480);
      ASSERT_EQ(part.size(), in.size());
      EXPECT_EQ(cv::norm(part, whole(in), cv::NORM_INF), 0.0) << w;
      EXPECT_GT(cv::norm(part, cv::NORM_L1), 0.0);
      const cv::Mat depth = renderer->lastDepth();
      ASSERT_EQ(depth.size(), in.size());
      cv::Mat finite = depth == wholeDepth(in);
      EXPECT_EQ(cv::countNonZero(finite), in.area()) << w;
    }
    cam.window = cv::Rect(700, 500, 20, 20);  // outside: the whole frame
    EXPECT_EQ(cv::norm(renderer->render(s, cam), whole, cv::NORM_INF), 0.0);
  }
}

TEST_F(RenderTest, FloorIsTexturedNotUniform) {
  const cv::Mat img = renderer->render(Scene{}, camera());
  cv::Scalar mean;
  cv::Scalar stddev;
  cv::meanStdDev(img(cv::Rect(0, 300, 640, 180)), mean, stddev);
  EXPECT_GT(stddev[0], 5.0);
}

TEST_F(RenderTest, SeveralRenderersAndThreads) {
  Scene s = plainScene();
  s.robots = {robotAt(1, 1.5, 0.0), robotAt(2, 2.0, 0.6, 0.4)};
  const cv::Mat a = renderer->render(s, camera());
  Renderer second(RendererConfig{});
  EXPECT_EQ(cv::norm(a, second.render(s, camera()), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a, renderer->render(s, camera()), cv::NORM_INF), 0.0);
  cv::Mat fromThread;
  std::thread t([&] { fromThread = renderer->render(s, camera()); });
  t.join();
  EXPECT_EQ(cv::norm(a, fromThread, cv::NORM_INF), 0.0);
  // Two renderers on two threads at the same time.
  cv::Mat x;
  cv::Mat y;
  std::thread tx([&] {
    for (int i = 0; i < 5; ++i) x = second.render(s, camera());
  });
  std::thread ty([&] {
    for (int i = 0; i < 5; ++i) y = renderer->render(s, camera());
  });
  tx.join();
  ty.join();
  EXPECT_EQ(cv::norm(a, x, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a, y, cv::NORM_INF), 0.0);
}

// Area-averaged ideal of pixel (u, v) on the marker of side 4: the mean
// over 16x16 sub-pixel rays of the code cell each ray hits (white/black
// levels given), or nullopt if any ray misses the marker.
std::optional<double> idealPixel(const CameraSpec& cam, const SceneRobot& r, int u, int v,
                                 double white, double black) {
  const auto& g = r.markers;
  const markers::FaceFrame f = markers::faceFrame(g, 4);
  const Eigen::Isometry3d T = robotToWorld(r.pose);
  const Eigen::Vector3d c = T * f.centre;
  const Eigen::Vector3d n = T.linear() * f.normal;
  const Eigen::Vector3d right = T.linear() * f.right;
  const Eigen::Vector3d up = T.linear() * f.up;
  const cv::Mat grid = markers::codeImage(markers::Codebook::standard().bits(r.id, 4), g.layout,
                                          cv::Size(g.layout.totalCols(), g.layout.totalRows()));
  const Eigen::Vector3d o = cam.world_from_camera.translation();
  double sum = 0.0;
  constexpr int kSub = 16;
  for (int i = 0; i < kSub; ++i) {
    for (int j = 0; j < kSub; ++j) {
      const double x = u - 0.5 + (i + 0.5) / kSub;
      const double y = v - 0.5 + (j + 0.5) / kSub;
      const Eigen::Vector3d d = cam.world_from_camera.linear() *
                                Eigen::Vector3d((x - cam.intrinsics.cx) / cam.intrinsics.fx,
                                                (y - cam.intrinsics.cy) / cam.intrinsics.fy, 1.0);
      const Eigen::Vector3d p = o + d * ((c - o).dot(n) / d.dot(n));
      const double fu = (p - c).dot(right) / g.face_width + 0.5;  // 0..1 left to right
      const double fv = 0.5 - (p - c).dot(up) / g.face_height;    // 0..1 top to bottom
      if (fu < 0 || fu >= 1 || fv < 0 || fv >= 1) return std::nullopt;
      const bool w = grid.at<std::uint8_t>(int(fv * grid.rows), int(fu * grid.cols)) > 128;
      sum += w ? white : black;
    }
  }
  return sum / (kSub * kSub);
}

TEST_F(RenderTest, DistantMarkersAverageInsteadOfAliasing) {
  // At 12 m a code cell is ~1 px: mipmapping makes each pixel close to the
  // area average of the cells it covers, not a random pick of black or white.
  SceneRobot r = robotAt(1, 12.0, 0.0);
  Scene s = plainScene();
  s.robots = {r};
  const CameraSpec cam = camera();
  const cv::Mat img = renderer->render(s, cam);
  // White and black levels from a near, square-on render of the same face.
  Scene nearScene = plainScene();
  SceneRobot nearRobot = robotAt(1, 1.0, 0.0);
  nearScene.robots = {nearRobot};
  const cv::Mat nearImg = renderer->render(nearScene, cam);
  const markers::FaceFrame f = markers::faceFrame(r.markers, 4);
  const Eigen::Vector2d pw =
      pixelOf(cam, nearRobot,
              f.toRobot(0.5 * (0.5 * r.markers.face_width + 0.5 * r.markers.sideLength()), 0.0));
  const Eigen::Vector2d pb = pixelOf(
      cam, nearRobot, f.toRobot(0.5 * r.markers.face_width - 0.5 * r.markers.cellWidth(), 0.0));
  const double white = nearImg.at<std::uint8_t>(int(std::lround(pw.y())), int(std::lround(pw.x())));
  const double black = nearImg.at<std::uint8_t>(int(std::lround(pb.y())), int(std::lround(pb.x())));
  double err = 0.0;
  double spread = 0.0;
  int count = 0;
  for (int v = 0; v < img.rows; ++v) {
    for (int u = 0; u < img.cols; ++u) {
      const auto ideal = idealPixel(cam, r, u, v, white, black);
      if (!ideal) continue;
      err += std::abs(img.at<std::uint8_t>(v, u) - *ideal);
      spread += std::abs(*ideal - 0.5 * (white + black));
      ++count;
    }
  }
  ASSERT_GT(count, 20);
  // Seen: 3.3 grey levels with mipmaps, 20.5 with plain linear filtering,
  // against an ideal spread of 68.5 around mid grey.
  EXPECT_LT(err / count, 10.0);
  EXPECT_GT(spread / count, 30.0);  // the ideal is not flat: the test can tell
}

TEST(RendererErrors, NoEglIsAClearErrorNotACrash) {
  // In a fresh process (threadsafe death tests re-run the binary), hide every
  // EGL vendor from GLVND: the constructor must throw core::Error.
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        setenv("__EGL_VENDOR_LIBRARY_FILENAMES", "/nonexistent/visform-test.json", 1);
        try {
          Renderer r;
        } catch (const core::Error& e) {
          std::fprintf(stderr, "%s\n", e.what());
          std::_Exit(3);
        }
        std::_Exit(0);
      },
      ::testing::ExitedWithCode(3), "cannot initialise EGL");
}

TEST(RendererErrors, BadConfigIsAnInputError) {
  RendererConfig c;
  c.width = 0;
  EXPECT_THROW(Renderer{c}, core::InputError);
}

}  // namespace
}  // namespace visform::render
