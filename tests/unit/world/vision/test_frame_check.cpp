// The vision service reads a frame only if its header matches its bytes.
#include <gtest/gtest.h>

#include "frame_check.hpp"

using visform::vision_service::frameProblem;

TEST(FrameCheck, AcceptsWellFormedFrames) {
  EXPECT_EQ(frameProblem(640, 480, 640, "mono8", 640 * 480), "");
  EXPECT_EQ(frameProblem(640, 480, 1920, "rgb8", 1920 * 480), "");
  EXPECT_EQ(frameProblem(4, 2, 8, "mono8", 16), "");  // padded rows
}

TEST(FrameCheck, RejectsWhatWouldBeReadOutOfBounds) {
  EXPECT_NE(frameProblem(640, 480, 640, "mono8", 640 * 480 - 1).find("needs 307200"),
            std::string::npos);
  EXPECT_NE(frameProblem(640, 480, 640, "rgb8", 640 * 480 * 3).find("step 640"), std::string::npos);
  EXPECT_NE(frameProblem(640, 480, 640, "bgr16", 640 * 480).find("encoding 'bgr16'"),
            std::string::npos);
  EXPECT_NE(frameProblem(0, 480, 0, "mono8", 0).find("empty"), std::string::npos);
  EXPECT_NE(frameProblem(100000, 1, 100000, "mono8", 100000).find("too large"), std::string::npos);
  // step * height overflowing 32 bits must not wrap to a small number.
  EXPECT_NE(frameProblem(16384, 16384, 4294967295u, "mono8", 1000), "");
}

using visform::vision_service::FrameWindow;
using visform::vision_service::windowProblem;

TEST(FrameCheck, AWindowedFrameIsPlacedByItsTicksWindow) {
  const FrameWindow whole{};
  const FrameWindow w{100, 50, 200, 120};
  EXPECT_EQ(windowProblem(640, 480, &whole, 640, 480), "");
  EXPECT_EQ(windowProblem(320, 240, &whole, 640, 480), "");  // another resolution: its CameraInfo
  EXPECT_EQ(windowProblem(200, 120, &w, 640, 480), "");
  EXPECT_EQ(windowProblem(640, 480, nullptr, 640, 480), "");  // no pan state: whole is whole
}

TEST(FrameCheck, AWindowedFrameThatCannotBePlacedIsRejected) {
  const FrameWindow w{100, 50, 200, 120};
  EXPECT_NE(windowProblem(201, 120, &w, 640, 480).find("its window is 200x120"), std::string::npos);
  EXPECT_NE(windowProblem(200, 120, nullptr, 640, 480).find("its window is unknown"),
            std::string::npos);
  const FrameWindow outside{500, 400, 200, 120};
  EXPECT_NE(windowProblem(200, 120, &outside, 640, 480).find("outside the camera's 640x480"),
            std::string::npos);
  const FrameWindow huge{4294967295u, 0, 200, 120};  // x + width must not wrap
  EXPECT_NE(windowProblem(200, 120, &huge, 640, 480), "");
}
