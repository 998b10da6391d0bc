// Who may use which topics, in which partitions: the one rule behind both the
// isolation audit (isolation.hpp, judged on discovery data afterwards) and the
// DDS Security permissions documents (permissions.hpp, enforced by the
// middleware), so the two cannot disagree (docs/architecture.md §1, docs/security.md).
//
//   robot<k>/vision      reads its camera (image_raw, camera_info, pan) and rt/clock,
//                        writes its observations, pan_cmd and status
//   robot<k>/controller  reads its odom, observations and rt/clock, writes cmd_vel and status
//   robot<k>/<other>     reads and writes only rt/robot<k>/..., reads rt/clock
//   all of them          in partition robot<k> only
//   world                every rt/ topic, partitions world and robot<k>
//   audit                nothing (it only reads discovery)
// Any other name has no grant: unrestricted by the audit, and no identity can
// be made for it.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace visform::dds {

enum class EndpointKind { Writer, Reader };

// Topic and partition names are fnmatch patterns, as in a DDS Security
// permissions document ("rt/robot2/*").
struct Grant {
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
  std::vector<std::string> partitions;
};

std::optional<Grant> accessGrant(std::string_view participantName);

// Whether `name` matches one of `patterns` (fnmatch, as Fast DDS matches them).
bool matchesAny(const std::vector<std::string>& patterns, std::string_view name);

}  // namespace visform::dds
