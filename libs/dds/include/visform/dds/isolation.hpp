// The isolation rule of docs/architecture.md §1, checked by the audit (tools/audit) on
// every endpoint discovered in a run: a robot-scoped participant
// ("robot<k>/<service>") may only have endpoints on its own robot's topics
// (rt/robot<k>/...) and on rt/clock, in partition "robot<k>" only, and never
// on ground truth. Participants with other names are not restricted.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace visform::dds {

// Why this endpoint breaks isolation, or nullopt when it is allowed.
std::optional<std::string> isolationViolation(std::string_view participantName, std::string_view topic,
                                              const std::vector<std::string>& partitions);

}  // namespace visform::dds
