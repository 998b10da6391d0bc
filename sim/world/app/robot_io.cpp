#include "robot_io.hpp"

#include <algorithm>
#include <limits>

#include "visform/messages/observation.hpp"
#include "visform/world/oracle.hpp"

namespace visform::world {

RobotIo::RobotIo(dds::Participant& p, int robot, std::vector<int> leaders_of, bool lockstep,
                 bool oracle, bool camera)
    : id(robot),
      leaders(std::move(leaders_of)),
      odom(p.makeWriter<nav_msgs::msg::dds_::Odometry_PubSubType>(
          dds::topics::odom(robot), dds::qos::odom(), {dds::topics::robotPartition(robot)})),
      pan(p.makeWriter<visform::msg::PanPubSubType>(dds::topics::pan(robot), dds::qos::pan(dds::lossyLinksFromEnv()),
                                                    {dds::topics::robotPartition(robot)})),
      cmd(p.makeReader<geometry_msgs::msg::dds_::TwistStamped_PubSubType>(
          dds::topics::cmdVel(robot), dds::qos::cmdVel(), {dds::topics::robotPartition(robot)})),
      pan_cmd(p.makeReader<visform::msg::PanPubSubType>(dds::topics::panCommand(robot),
                                                        dds::qos::pan(dds::lossyLinksFromEnv()),
                                                        {dds::topics::robotPartition(robot)})) {
  const std::vector<std::string> part{dds::topics::robotPartition(robot)};
  if (oracle) {
    observations.emplace(p.makeWriter<visform::msg::ObservationsPubSubType>(
        dds::topics::observations(robot), dds::qos::observations(), part));
  } else if (camera) {
    image.emplace(p.makeWriter<sensor_msgs::msg::dds_::Image_PubSubType>(
        dds::topics::image(robot), dds::qos::image(lockstep, dds::lossyLinksFromEnv()), part));
    info.emplace(p.makeWriter<sensor_msgs::msg::dds_::CameraInfo_PubSubType>(
        dds::topics::cameraInfo(robot), dds::qos::cameraInfo(), part));
  }
}

std::vector<std::string> RobotIo::missing() const {
  // Its controller reads odometry (and, oracle, observations) and writes
  // cmd_vel; its vision service reads the camera and pan state and writes
  // pan commands.
  std::vector<std::string> out;
  if (odom.matchedReaders() < 1 || cmd.matchedWriters() < 1 ||
      (observations && observations->matchedReaders() < 1))
    out.emplace_back("controller");
  if (image &&
      (image->matchedReaders() < 1 || pan.matchedReaders() < 1 || pan_cmd.matchedWriters() < 1))
    out.emplace_back("vision");
  return out;
}

std::vector<int> RobotIo::matchTotals(const std::string& service) const {
  if (service == "vision") {
    if (!image) return {};
    return {image->totalMatchedReaders(), pan.totalMatchedReaders(), pan_cmd.totalMatchedWriters()};
  }
  std::vector<int> out{odom.totalMatchedReaders(), cmd.totalMatchedWriters()};
  if (observations) out.push_back(observations->totalMatchedReaders());
  return out;
}

PanCommand toPanCommand(const visform::msg::Pan& m) {
  const auto& w = m.window();
  return {dds::toNanoseconds(m.stamp()), m.command(),
          Window{w.x_offset(), w.y_offset(), w.width(), w.height()}};
}

VelocityCommand toVelocityCommand(const geometry_msgs::msg::dds_::TwistStamped_& m) {
  return {dds::toNanoseconds(m.header().stamp()), m.twist().linear().x(), m.twist().angular().z()};
}

visform::msg::Pan panState(std::int64_t stamp_ns, const RobotTruth& self, const Window& window) {
  visform::msg::Pan m;
  m.stamp(dds::toTime(stamp_ns));
  m.angle(self.pan);
  m.command(self.pan_command);
  m.window().x_offset(window.x);
  m.window().y_offset(window.y);
  m.window().width(window.width);
  m.window().height(window.height);
  return m;
}

visform::msg::Observations oracleObservations(int observer, const std::vector<int>& leaders,
                                              const std::vector<RobotTruth>& truth,
                                              double camera_d, std::int64_t stamp_ns,
                                              std::int64_t frame_seq) {
  auto find = [&](int id) -> const RobotTruth& {
    return *std::find_if(truth.begin(), truth.end(),
                         [&](const RobotTruth& t) { return t.id == id; });
  };
  const RobotTruth& self = find(observer);
  visform::msg::Observations msg;
  msg.stamp(dds::toTime(stamp_ns));
  msg.observer(static_cast<std::uint32_t>(observer));
  msg.frame_seq(static_cast<std::uint64_t>(frame_seq));
  // No camera view: the followers' leaders only, whatever the pan (the
  // safety filter's view limits stay off, docs/safety.md).
  msg.pan(std::numeric_limits<double>::quiet_NaN());
  for (int leader : leaders) {
    const RobotTruth& l = find(leader);
    if (!l.alive) continue;  // a dead leader's process is gone: treat as not seen
    const OracleObservation o = oracleObservation(leader, l.pose, self.pose, camera_d, self.pan);
    msg.robots().push_back(messages::toMessage(
        leader, {.pc = {o.xc, o.yc, o.zc}, .theta_m = o.theta_m, .theta_t = o.theta_t,
                 .ell = o.ell, .alpha = o.alpha, .theta = o.theta}));
  }
  return msg;
}

}  // namespace visform::world
