#include "visform/dds/domain.hpp"

#include <charconv>
#include <cstdlib>
#include <string_view>

#include "visform/core/error.hpp"
#include "visform/dds/topics.hpp"

namespace visform::dds {
namespace {

// RTPS port mapping (7400 + 250 * domain + ...) stays below 65535 up to 232.
constexpr int kMaxDomain = 232;

std::string profileFromEnv() {
  const char* p = std::getenv("VISFORM_DDS_PROFILE");
  return p != nullptr ? std::string(p) : std::string();
}

}  // namespace

int domainFromEnv() {
  const char* env = std::getenv("VISFORM_DOMAIN");
  if (env == nullptr || *env == '\0') return kDefaultDomain;
  const std::string_view s(env);
  int d = -1;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), d);
  if (ec != std::errc() || end != s.data() + s.size() || d < 0 || d > kMaxDomain)
    throw core::InputError("VISFORM_DOMAIN='" + std::string(s) + "': must be an integer in [0, " +
                           std::to_string(kMaxDomain) + "]");
  return d;
}

ParticipantOptions robotOptions(int robot, const std::string& service) {
  ParticipantOptions o;
  o.name = topics::robotParticipantName(robot, service);
  o.partitions = {topics::robotPartition(robot)};
  o.domain = domainFromEnv();
  o.profile_file = profileFromEnv();
  return o;
}

ParticipantOptions namedOptions(const std::string& name, std::vector<std::string> partitions) {
  ParticipantOptions o;
  o.name = name;
  o.partitions = std::move(partitions);
  o.domain = domainFromEnv();
  o.profile_file = profileFromEnv();
  return o;
}

}  // namespace visform::dds
