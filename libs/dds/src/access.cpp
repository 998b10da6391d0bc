#include "visform/dds/access.hpp"

#include <fnmatch.h>

#include "visform/dds/topics.hpp"

namespace visform::dds {

std::optional<Grant> accessGrant(std::string_view participantName) {
  if (const auto k = topics::robotOfParticipant(participantName)) {
    const std::string service(participantName.substr(participantName.find('/') + 1));
    const std::string clock(topics::kClock);
    Grant g;
    g.partitions = {topics::robotPartition(*k)};
    if (service == "vision") {
      g.subscribe = {topics::image(*k), topics::cameraInfo(*k), topics::pan(*k), clock};
      g.publish = {topics::observations(*k), topics::panCommand(*k), topics::status(*k)};
    } else if (service == "controller") {
      g.subscribe = {topics::odom(*k), topics::observations(*k), clock};
      g.publish = {topics::cmdVel(*k), topics::status(*k)};
    } else {
      g.subscribe = {topics::robotPrefix(*k) + "*", clock};
      g.publish = {topics::robotPrefix(*k) + "*", clock};
    }
    return g;
  }
  if (participantName == "world")
    return Grant{{"rt/*"}, {"rt/*"}, {std::string(topics::kWorldPartition), "robot*"}};
  if (participantName == "audit") return Grant{};
  return std::nullopt;
}

bool matchesAny(const std::vector<std::string>& patterns, std::string_view name) {
  const std::string s(name);
  for (const auto& p : patterns)
    if (::fnmatch(p.c_str(), s.c_str(), 0) == 0) return true;
  return false;
}

}  // namespace visform::dds
