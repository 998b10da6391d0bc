#include "visform/dds/topics.hpp"

#include <charconv>

namespace visform::dds::topics {
namespace {

// Parses "robot<k>" at the start of `s` followed by `terminator`; k >= 0.
std::optional<int> parseRobot(std::string_view s, char terminator) {
  constexpr std::string_view kRobot = "robot";
  if (!s.starts_with(kRobot)) return std::nullopt;
  s.remove_prefix(kRobot.size());
  int k = -1;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), k);
  if (ec != std::errc() || end == s.data() || k < 0) return std::nullopt;
  if (s.front() == '0' && end - s.data() > 1) return std::nullopt;  // no "robot01"
  if (end == s.data() + s.size() || *end != terminator) return std::nullopt;
  return k;
}

}  // namespace

std::string robotPrefix(int robot) { return "rt/robot" + std::to_string(robot) + "/"; }
std::string image(int robot) { return robotPrefix(robot) + "camera/image_raw"; }
std::string cameraInfo(int robot) { return robotPrefix(robot) + "camera/camera_info"; }
std::string pan(int robot) { return robotPrefix(robot) + "camera/pan"; }
std::string panCommand(int robot) { return robotPrefix(robot) + "camera/pan_cmd"; }
std::string odom(int robot) { return robotPrefix(robot) + "odom"; }
std::string observations(int robot) { return robotPrefix(robot) + "observations"; }
std::string cmdVel(int robot) { return robotPrefix(robot) + "cmd_vel"; }
std::string status(int robot) { return robotPrefix(robot) + "status"; }

std::optional<int> robotOfTopic(std::string_view topic) {
  constexpr std::string_view kRt = "rt/";
  if (!topic.starts_with(kRt)) return std::nullopt;
  return parseRobot(topic.substr(kRt.size()), '/');
}

std::string robotPartition(int robot) { return "robot" + std::to_string(robot); }

std::string robotParticipantName(int robot, std::string_view service) {
  return robotPartition(robot) + "/" + std::string(service);
}

std::optional<int> robotOfParticipant(std::string_view participantName) {
  return parseRobot(participantName, '/');
}

}  // namespace visform::dds::topics
