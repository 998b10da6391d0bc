#include "visform/dds/domain.hpp"

#include <charconv>
#include <cstdlib>
#include <filesystem>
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

std::string securityFromEnv() {
  const char* p = std::getenv("VISFORM_DDS_SECURITY");
  return p != nullptr ? std::string(p) : std::string();
}

}  // namespace

std::vector<std::pair<std::string, std::string>> securityProperties(const std::string& securityDir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path dir = fs::absolute(securityDir, ec);
  if (ec || !fs::is_directory(dir))
    throw core::InputError("VISFORM_DDS_SECURITY='" + securityDir + "': no such folder");
  const auto file = [&](const char* name) {
    const fs::path f = dir / name;
    if (!fs::is_regular_file(f)) throw core::InputError(f.string() + ": missing (deploy/swarm keys makes it)");
    return "file://" + f.lexically_normal().string();
  };
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.", access = "dds.sec.access.builtin.Access-Permissions.";
  return {{"dds.sec.auth.plugin", "builtin.PKI-DH"},
          {auth + "identity_ca", file("identity_ca.pem")},
          {auth + "identity_certificate", file("cert.pem")},
          {auth + "private_key", file("key.pem")},
          {"dds.sec.access.plugin", "builtin.Access-Permissions"},
          {access + "permissions_ca", file("permissions_ca.pem")},
          {access + "governance", file("governance.p7s")},
          {access + "permissions", file("permissions.p7s")},
          {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"}};
}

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

bool lossyLinksFromEnv() {
  const char* env = std::getenv("VISFORM_DDS_LOSSY");
  if (env == nullptr || *env == '\0') return false;
  const std::string_view s(env);
  if (s == "1") return true;
  if (s == "0") return false;
  throw core::InputError("VISFORM_DDS_LOSSY='" + std::string(s) + "': use 1 or 0");
}

ParticipantOptions robotOptions(int robot, const std::string& service) {
  ParticipantOptions o;
  o.name = topics::robotParticipantName(robot, service);
  o.partitions = {topics::robotPartition(robot)};
  o.domain = domainFromEnv();
  o.profile_file = profileFromEnv();
  o.security_dir = securityFromEnv();
  return o;
}

ParticipantOptions namedOptions(const std::string& name, std::vector<std::string> partitions) {
  ParticipantOptions o;
  o.name = name;
  o.partitions = std::move(partitions);
  o.domain = domainFromEnv();
  o.profile_file = profileFromEnv();
  o.security_dir = securityFromEnv();
  return o;
}

}  // namespace visform::dds
