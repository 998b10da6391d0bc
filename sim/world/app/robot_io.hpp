#pragma once
// One robot's endpoints on the world's participant (dds::topics, partition
// robot<k>) and the conversions between its messages and the WorldCore's
// plain types.

#include <geometry_msgs/msg/TwistStampedPubSubTypes.h>
#include <nav_msgs/msg/OdometryPubSubTypes.h>
#include <sensor_msgs/msg/CameraInfoPubSubTypes.h>
#include <sensor_msgs/msg/ImagePubSubTypes.h>
#include <visform/msg/ObservationsPubSubTypes.h>
#include <visform/msg/PanPubSubTypes.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "visform/dds/dds.hpp"
#include "visform/dds/odometry.hpp"
#include "visform/model/dead_reckoning.hpp"
#include "visform/world/world.hpp"
#include "visform/world/world_core.hpp"

namespace visform::world {

struct RobotIo {
  // camera: with vision in the loop, the robot has leaders to look at (a
  // formation leader follows its trajectory blind: no frames, no vision service).
  RobotIo(dds::Participant& p, int robot, std::vector<int> leaders, bool lockstep, bool oracle,
          bool camera);
  // What of this robot's services has not matched yet ("controller", "vision").
  std::vector<std::string> missing() const;
  // Matches so far of each endpoint of `service` (controller or vision): a
  // restarted service has matched again once every one of them grew.
  std::vector<int> matchTotals(const std::string& service) const;

  int id = 0;
  std::vector<int> leaders;  // its formation leaders (oracle observations)
  dds::Writer<nav_msgs::msg::dds_::Odometry_PubSubType> odom;
  dds::Writer<visform::msg::PanPubSubType> pan;
  dds::Reader<geometry_msgs::msg::dds_::TwistStamped_PubSubType> cmd;
  dds::Reader<visform::msg::PanPubSubType> pan_cmd;
  std::optional<dds::Writer<visform::msg::ObservationsPubSubType>> observations;   // oracle
  std::optional<dds::Writer<sensor_msgs::msg::dds_::Image_PubSubType>> image;      // vision
  std::optional<dds::Writer<sensor_msgs::msg::dds_::CameraInfo_PubSubType>> info;  // vision
  dds::OdometryMsg last_odom;  // this tick's, sent again while its command is missing
  model::DeadReckoning dead_reckoning;  // the pose in last_odom
  Odometry last_rates;                  // the rates it is advanced with to the next tick
};

PanCommand toPanCommand(const visform::msg::Pan& m);
VelocityCommand toVelocityCommand(const geometry_msgs::msg::dds_::TwistStamped_& m);
// The camera/pan state of a frame at stamp_ns drawn in `window`.
visform::msg::Pan panState(std::int64_t stamp_ns, const RobotTruth& self, const Window& window);
// The exact observations of `observer`'s live leaders (eq 5.1–5.3, 4.2–4.4)
// from the true poses `truth`; its camera sits camera_d ahead of its axle.
visform::msg::Observations oracleObservations(int observer, const std::vector<int>& leaders,
                                              const std::vector<RobotTruth>& truth,
                                              double camera_d, std::int64_t stamp_ns,
                                              std::int64_t frame_seq);

}  // namespace visform::world
