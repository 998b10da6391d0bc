#include "visform/dds/isolation.hpp"

#include "visform/dds/topics.hpp"

namespace visform::dds {
namespace {

std::optional<std::string> judge(std::string_view participantName, std::string_view topic,
                                 const std::vector<std::string>& partitions, std::optional<EndpointKind> kind) {
  const auto k = topics::robotOfParticipant(participantName);
  if (!k) return std::nullopt;
  const auto grant = accessGrant(participantName);
  std::string reason;
  const auto add = [&reason](const std::string& r) { reason += (reason.empty() ? "" : "; ") + r; };
  const auto own = "robot" + std::to_string(*k);
  const bool mayWrite = matchesAny(grant->publish, topic);
  const bool mayRead = matchesAny(grant->subscribe, topic);
  const bool allowed = !kind ? (mayWrite || mayRead) : *kind == EndpointKind::Writer ? mayWrite : mayRead;
  if (!allowed) {
    const auto j = topics::robotOfTopic(topic);
    if (topic == topics::kGroundTruth)
      add("ground truth is not for robots");
    else if (j && *j != *k)
      add("topic of robot" + std::to_string(*j) + ", not of " + own);
    else if (!j && topic != topics::kClock)
      add("topic outside " + own + "'s namespace rt/" + own + "/");
    else
      add(std::string(participantName) + " may not " +
          (kind == EndpointKind::Writer ? "write " : "read ") + std::string(topic));
  }
  bool partitionsOk = !partitions.empty();
  for (const auto& p : partitions) partitionsOk = partitionsOk && matchesAny(grant->partitions, p);
  if (!partitionsOk) {
    std::string list, want;
    for (const auto& p : partitions) list += (list.empty() ? "" : ",") + p;
    for (const auto& p : grant->partitions) want += (want.empty() ? "" : ",") + p;
    add("partition [" + list + "] is not [" + want + "]");
  }
  if (reason.empty()) return std::nullopt;
  return reason;
}

}  // namespace

std::optional<std::string> isolationViolation(std::string_view participantName, std::string_view topic,
                                              const std::vector<std::string>& partitions, EndpointKind kind) {
  return judge(participantName, topic, partitions, kind);
}

std::optional<std::string> isolationViolation(std::string_view participantName, std::string_view topic,
                                              const std::vector<std::string>& partitions) {
  return judge(participantName, topic, partitions, std::nullopt);
}

}  // namespace visform::dds
