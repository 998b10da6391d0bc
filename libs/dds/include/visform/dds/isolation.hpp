// The isolation rule of docs/architecture.md §1, checked by the audit (tools/audit) on
// every endpoint discovered in a run: a robot-scoped participant
// ("robot<k>/<service>") may only have the endpoints its access grant
// (access.hpp) allows: its own robot's topics (rt/robot<k>/...) and rt/clock,
// each service only in its own direction, in partition "robot<k>" only, and
// never on ground truth. The DDS Security permissions documents come from the
// same grant (permissions.hpp). Participants with other names are not
// restricted here.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "visform/dds/access.hpp"

namespace visform::dds {

// Why this endpoint breaks isolation, or nullopt when it is allowed.
std::optional<std::string> isolationViolation(std::string_view participantName, std::string_view topic,
                                              const std::vector<std::string>& partitions, EndpointKind kind);
// The same when the direction is unknown: allowed if either direction is.
std::optional<std::string> isolationViolation(std::string_view participantName, std::string_view topic,
                                              const std::vector<std::string>& partitions);

}  // namespace visform::dds
