// Topic names of docs/architecture.md §2 (ROS 2 naming: "rt/" prefix), one function each.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace visform::dds::topics {

inline constexpr std::string_view kClock = "rt/clock";
inline constexpr std::string_view kGroundTruth = "rt/world/ground_truth";

std::string robotPrefix(int robot);    // "rt/robot<k>/"
std::string image(int robot);          // rt/robot<k>/camera/image_raw
std::string cameraInfo(int robot);     // rt/robot<k>/camera/camera_info
std::string pan(int robot);            // rt/robot<k>/camera/pan      (world -> vision: state)
std::string panCommand(int robot);     // rt/robot<k>/camera/pan_cmd  (vision -> world: command)
std::string odom(int robot);           // rt/robot<k>/odom
std::string observations(int robot);   // rt/robot<k>/observations
std::string cmdVel(int robot);         // rt/robot<k>/cmd_vel
std::string status(int robot);         // rt/robot<k>/status

// The robot a topic belongs to: 3 for "rt/robot3/odom", nullopt for
// "rt/clock", "rt/world/ground_truth" or anything else.
std::optional<int> robotOfTopic(std::string_view topic);

// Partition and participant names of robot-scoped participants.
std::string robotPartition(int robot);                           // "robot<k>"
std::string robotParticipantName(int robot, std::string_view service);  // "robot<k>/<service>"
// The robot of a participant name "robot<k>/<service>", nullopt otherwise.
std::optional<int> robotOfParticipant(std::string_view participantName);

inline constexpr std::string_view kWorldPartition = "world";

}  // namespace visform::dds::topics
