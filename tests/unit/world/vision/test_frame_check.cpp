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
