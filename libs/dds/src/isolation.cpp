#include "visform/dds/isolation.hpp"

#include "visform/dds/topics.hpp"

namespace visform::dds {

std::optional<std::string> isolationViolation(std::string_view participantName, std::string_view topic,
                                              const std::vector<std::string>& partitions) {
  const auto k = topics::robotOfParticipant(participantName);
  if (!k) return std::nullopt;
  std::string reason;
  const auto add = [&reason](const std::string& r) { reason += (reason.empty() ? "" : "; ") + r; };
  const auto own = "robot" + std::to_string(*k);
  if (topic == topics::kGroundTruth) {
    add("ground truth is not for robots");
  } else if (topic != topics::kClock) {
    const auto j = topics::robotOfTopic(topic);
    if (!j)
      add("topic outside " + own + "'s namespace rt/" + own + "/");
    else if (*j != *k)
      add("topic of robot" + std::to_string(*j) + ", not of " + own);
  }
  if (partitions.size() != 1 || partitions.front() != topics::robotPartition(*k)) {
    std::string list;
    for (const auto& p : partitions) list += (list.empty() ? "" : ",") + p;
    add("partition [" + list + "] is not [" + own + "]");
  }
  if (reason.empty()) return std::nullopt;
  return reason;
}

}  // namespace visform::dds
