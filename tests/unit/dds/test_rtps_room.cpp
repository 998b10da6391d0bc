// The RTPS protection room (libs/dds/src/rtps_room.cpp) must be bound in a
// DDS program: libfastrtps's insert_submessage calls come to this program's
// definition. What it prevents is shown by the security_room test.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "visform/dds/rtps_room.hpp"

namespace {

TEST(RtpsRoom, BoundOnceEnabled) {
  if (const char* v = std::getenv("VISFORM_RTPS_ROOM"); v != nullptr && std::string(v) == "0")
    GTEST_SKIP() << "VISFORM_RTPS_ROOM=0";
  EXPECT_TRUE(visform::dds::enableRtpsRoom());
  EXPECT_TRUE(visform::dds::rtpsRoomActive());
}

}  // namespace
