#include "visform/dds/odometry.hpp"

#include <cmath>
#include <string>

#include "visform/dds/time.hpp"

namespace visform::dds {

OdometryMsg makeOdometry(int robot, const OdometryReading& reading,
                         const core::Pose2& dead_reckoned) {
  const std::string prefix = "robot" + std::to_string(robot);
  OdometryMsg m;
  m.header().stamp(toTime(reading.stamp_ns));
  m.header().frame_id(prefix + "/odom");
  m.child_frame_id(prefix + "/base_link");
  m.pose().pose().position().x(dead_reckoned.x);
  m.pose().pose().position().y(dead_reckoned.y);
  // A rotation about z by theta: (0, 0, sin(theta/2), cos(theta/2)).
  m.pose().pose().orientation().z(std::sin(dead_reckoned.theta / 2.0));
  m.pose().pose().orientation().w(std::cos(dead_reckoned.theta / 2.0));
  m.twist().twist().linear().x(reading.v);
  m.twist().twist().angular().z(reading.omega);
  return m;
}

OdometryReading readOdometry(const OdometryMsg& msg) {
  return {toNanoseconds(msg.header().stamp()), msg.twist().twist().linear().x(),
          msg.twist().twist().angular().z()};
}

core::Pose2 readOdometryPose(const OdometryMsg& msg) {
  const auto& p = msg.pose().pose();
  return {p.position().x(), p.position().y(),
          2.0 * std::atan2(p.orientation().z(), p.orientation().w())};
}

}  // namespace visform::dds
