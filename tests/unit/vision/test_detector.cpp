#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>

#include "face_scene.hpp"
#include "visform/core/error.hpp"
#include "visform/vision/detector.hpp"

namespace visform::vision {
namespace {

using testing::drawFace;
using testing::PlacedFace;

const Detection* find(const Detections& d, int robot, int face) {
  for (const auto& m : d.markers) {
    if (m.robot == robot && m.face == face) return &m;
  }
  return nullptr;
}

bool inView(const PlacedFace& f, double margin = 8.0) {
  for (const auto& c : f.corners) {
    if (c.x < margin || c.y < margin || c.x > 639 - margin || c.y > 479 - margin) return false;
  }
  return true;
}

double cornerError(const Detection& d, const PlacedFace& f) {
  double e = 0.0;
  for (int i = 0; i < 4; ++i)
    e = std::max(e, static_cast<double>(cv::norm(d.corners[i] - f.corners[i])));
  return e;
}

// Quads under random perspective: every sub-pixel corner within 0.5 px.
TEST(Detector, CornersWithinHalfPixelUnderRandomHomographies) {
  core::Rng rng(101);
  const auto K = testing::testK();
  Detector det;
  int total = 0;
  std::vector<double> errors;
  for (int k = 0; k < 150; ++k) {
    cv::Mat img = testing::background(rng);
    const RigidPose pose = testing::randomPose(rng, rng.uniform(0.5, 2.5), 1.0);
    const int robot = rng.uniformInt(0, 43), face = rng.uniformInt(0, 7);
    const PlacedFace f = drawFace(img, K, pose, robot, face);
    if (!inView(f)) continue;
    ++total;
    const Detections& d = det.detect(img);
    const Detection* m = find(d, robot, face);
    if (m) errors.push_back(cornerError(*m, f));
  }
  ASSERT_GE(static_cast<int>(errors.size()), total - 1);
  std::sort(errors.begin(), errors.end());
  const double p95 = errors[errors.size() * 95 / 100];
  double mean = 0.0;
  for (double e : errors) mean += e / errors.size();
  EXPECT_LT(errors.back(), 0.5);
  std::cout << "worst-corner error per face: mean " << mean << " px, p95 " << p95 << " px, max "
            << errors.back() << " px over " << errors.size() << "/" << total << "\n";
}

// Cross-ratio decoding under random homographies and sensor noise: every
// accepted read is the right (robot, face), nearly all are read.
TEST(Detector, DecodesUnderRandomHomographiesAndNoise) {
  core::Rng rng(102);
  const auto K = testing::testK();
  Detector det;
  int total = 0, correct = 0, wrong = 0;
  for (int k = 0; k < 300; ++k) {
    cv::Mat img = testing::background(rng);
    const RigidPose pose = testing::randomPose(rng, rng.uniform(0.4, 3.0), 1.1);
    const int robot = rng.uniformInt(0, 43), face = rng.uniformInt(0, 7);
    const PlacedFace f = drawFace(img, K, pose, robot, face);
    testing::addNoise(img, rng, k % 2 ? 5.0 : 10.0);
    // Counted when fully in view and seen within 60 degrees of its normal.
    const double view = std::acos(std::abs(pose.R.col(2).dot(pose.t.normalized())));
    const bool counted = inView(f) && view < 1.047;
    if (counted) ++total;
    for (const auto& m : det.detect(img).markers) {
      if (m.robot == robot && m.face == face) {
        correct += counted ? 1 : 0;
      } else {
        ++wrong;
      }
    }
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_GE(correct, 0.99 * total) << correct << "/" << total;
}

// Several robots in one frame, one of them half hidden behind an obstacle:
// the visible ones are read, the hidden one is rejected, nothing is misread.
TEST(Detector, SeveralMarkersAndPartialOcclusion) {
  core::Rng rng(103);
  const auto K = testing::testK();
  Detector det;
  for (int k = 0; k < 30; ++k) {
    cv::Mat img = testing::background(rng);
    std::vector<PlacedFace> faces;
    for (int j = 0; j < 3; ++j) {
      RigidPose p;
      p.R = Eigen::AngleAxisd(rng.uniform(-0.6, 0.6), Eigen::Vector3d::UnitY()).toRotationMatrix();
      p.t = Eigen::Vector3d(-0.45 + 0.45 * j, rng.uniform(-0.1, 0.1), 1.4);
      faces.push_back(drawFace(img, K, p, 3 * k % 40 + j, j + 2));
    }
    // Occlude the left half of the middle face.
    const PlacedFace& mid = faces[1];
    const float xm = 0.5f * (mid.corners[0].x + mid.corners[1].x);
    cv::rectangle(img, cv::Point(0, 0), cv::Point(static_cast<int>(xm), 479), cv::Scalar(70),
                  cv::FILLED);
    const Detections& d = det.detect(img);
    EXPECT_FALSE(find(d, mid.robot, mid.face));
    EXPECT_TRUE(find(d, faces[2].robot, faces[2].face));
    for (const auto& m : d.markers) {
      EXPECT_TRUE(m.robot == faces[2].robot && m.face == faces[2].face) << m.robot << "/" << m.face;
    }
  }
}

cv::Rect boxOf(const PlacedFace& f, int margin) {
  cv::Rect b = cv::boundingRect(std::vector<cv::Point2f>(f.corners.begin(), f.corners.end()));
  return cv::Rect(b.x - margin, b.y - margin, b.width + 2 * margin, b.height + 2 * margin);
}

// Searching a region (a tracker's shortcut): inside it the same markers as in
// the whole image, with the same corners; outside it nothing; a marker cut by
// its edge rejected; a region partly off the image clipped; none at all
// when it is wholly off the image.
TEST(Detector, ARegionFindsWhatTheWholeImageFindsInsideIt) {
  core::Rng rng(107);
  const auto K = testing::testK();
  Detector whole, part;
  int compared = 0;
  for (int k = 0; k < 20; ++k) {
    cv::Mat img = testing::background(rng);
    std::vector<PlacedFace> faces;
    for (int j = 0; j < 3; ++j) {
      RigidPose p;
      p.R = Eigen::AngleAxisd(rng.uniform(-0.5, 0.5), Eigen::Vector3d::UnitY()).toRotationMatrix();
      p.t = Eigen::Vector3d(-0.45 + 0.45 * j, rng.uniform(-0.1, 0.1), rng.uniform(1.2, 1.8));
      faces.push_back(drawFace(img, K, p, 3 * k % 40 + j, j + 2));
    }
    const Detections& all = whole.detect(img);
    const PlacedFace& mid = faces[1];
    const Detection* m = find(all, mid.robot, mid.face);
    ASSERT_TRUE(m) << k;
    const Detections& in = part.detect(img, boxOf(mid, 30));
    ASSERT_EQ(in.markers.size(), 1U) << k;  // the middle face only
    EXPECT_EQ(in.markers[0].robot, mid.robot);
    EXPECT_EQ(in.markers[0].face, mid.face);
    for (int i = 0; i < 4; ++i) EXPECT_LT(cv::norm(in.markers[0].corners[i] - m->corners[i]), 0.05) << k;
    ++compared;
    // The region's edge through the middle of the face: cut off, rejected.
    cv::Rect cut = boxOf(mid, 30);
    cut.width = static_cast<int>(0.5F * (mid.corners[0].x + mid.corners[1].x)) - cut.x;
    EXPECT_FALSE(find(part.detect(img, cut), mid.robot, mid.face)) << k;
  }
  EXPECT_EQ(compared, 20);
  // Partly off the image: clipped, and what lies inside is found.
  cv::Mat img = testing::background(rng);
  RigidPose p;
  p.t = Eigen::Vector3d(-0.45, 0.0, 1.4);
  const PlacedFace left = drawFace(img, K, p, 5, 1);
  const cv::Rect b = boxOf(left, 30);
  EXPECT_TRUE(find(part.detect(img, cv::Rect(-200, b.y, b.x + b.width + 200, b.height)), 5, 1));
  const Detections& none = part.detect(img, cv::Rect(700, 500, 50, 50));
  EXPECT_TRUE(none.markers.empty());
  EXPECT_EQ(none.contours, 0);
  EXPECT_TRUE(part.lastQuads().empty());
}

// A face seen at a grazing angle is rejected rather than misread.
TEST(Detector, GrazingViewsAreRejectedNotMisread) {
  core::Rng rng(104);
  const auto K = testing::testK();
  Detector det;
  int accepted = 0;
  for (int k = 0; k < 60; ++k) {
    cv::Mat img = testing::background(rng);
    RigidPose p;
    const double yaw = (k % 2 ? 1 : -1) * rng.uniform(1.45, 1.53);  // 83..88 degrees
    p.R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
    p.t = Eigen::Vector3d(rng.uniform(-0.2, 0.2), 0.0, rng.uniform(0.6, 2.0));
    const PlacedFace f = drawFace(img, K, p, k % 44, 4);
    testing::addNoise(img, rng, 3.0);
    for (const auto& m : det.detect(img).markers) {
      EXPECT_TRUE(m.robot == f.robot && m.face == f.face);
      ++accepted;
    }
  }
  EXPECT_LE(accepted, 10);
}

TEST(Detector, NoFalsePositivesOnClutter) {
  core::Rng rng(105);
  Detector det;
  for (int k = 0; k < 30; ++k) {
    cv::Mat img = testing::background(rng);
    // Random dark rectangles and blobs, a checkerboard patch.
    for (int j = 0; j < 15; ++j) {
      const cv::Point a(rng.uniformInt(0, 600), rng.uniformInt(0, 440));
      const cv::Point b = a + cv::Point(rng.uniformInt(8, 80), rng.uniformInt(8, 80));
      cv::rectangle(img, a, b, cv::Scalar(rng.uniform(0, 60)), cv::FILLED);
    }
    for (int y = 0; y < 8; ++y) {
      for (int x = 0; x < 8; ++x) {
        if ((x + y) % 2)
          cv::rectangle(img, cv::Rect(400 + 12 * x, 300 + 12 * y, 12, 12), cv::Scalar(20),
                        cv::FILLED);
      }
    }
    testing::addNoise(img, rng, 5.0);
    EXPECT_TRUE(det.detect(img).markers.empty());
  }
}

TEST(Detector, ColourInputUsesGreenChannel) {
  core::Rng rng(106);
  const auto K = testing::testK();
  cv::Mat img = testing::background(rng);
  RigidPose p;
  p.t = Eigen::Vector3d(0, 0, 1.0);
  drawFace(img, K, p, 7, 3);
  cv::Mat noise(img.size(), CV_8UC1);
  cv::randu(noise, 0, 255);
  cv::Mat bgr;
  cv::merge(std::vector<cv::Mat>{noise, img, noise}, bgr);  // only green carries the marker
  Detector det;
  const Detections& d = det.detect(bgr);
  ASSERT_EQ(d.markers.size(), 1u);
  EXPECT_EQ(d.markers[0].robot, 7);
  EXPECT_EQ(d.markers[0].face, 3);
  EXPECT_THROW(det.detect(cv::Mat()), core::InputError);
  // A mono call followed by a colour one leaves the caller's mono image alone.
  const cv::Mat mono = img.clone();
  det.detect(mono);
  det.detect(bgr);
  EXPECT_EQ(cv::norm(mono, img, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace visform::vision
