// Services write `using namespace visform;` and then `dds::...`: the public
// headers must not drag in Fast DDS's global `namespace dds` (from
// fastdds/dds/topic/Topic.hpp), or every such use is ambiguous. This file
// compiling is the test.
#include <gtest/gtest.h>
#include <geometry_msgs/msg/TwistStampedPubSubTypes.h>
#include <sensor_msgs/msg/ImagePubSubTypes.h>

#include "visform/dds/dds.hpp"
#include "visform/dds/isolation.hpp"

using namespace visform;

TEST(Headers, UsingNamespaceVisformKeepsDdsUnambiguous) {
  dds::Qos q = dds::qos::cmdVel();
  EXPECT_EQ(q.depth, 1);
  EXPECT_EQ(dds::topics::cmdVel(5), "rt/robot5/cmd_vel");
  EXPECT_EQ(dds::toNanoseconds(dds::toTime(42)), 42);
  using Writer = dds::Writer<geometry_msgs::msg::dds_::TwistStamped_PubSubType>;
  using Reader = dds::Reader<sensor_msgs::msg::dds_::Image_PubSubType>;
  static_assert(std::is_nothrow_move_constructible_v<Writer> && !std::is_copy_constructible_v<Writer>);
  static_assert(std::is_nothrow_move_constructible_v<Reader>);
}
