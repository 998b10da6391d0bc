#include "visform/dds/permissions.hpp"

#include <regex>
#include <sstream>

#include "visform/core/error.hpp"
#include "visform/dds/access.hpp"

namespace visform::dds {
namespace {

std::string escape(std::string_view s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string domains(const std::string& indent) {
  return indent + "<domains><id_range><min>" + std::to_string(kSecureDomainMin) + "</min><max>" +
         std::to_string(kSecureDomainMax) + "</max></id_range></domains>\n";
}

// <publish> or <subscribe>: the topics, in the grant's partitions (a rule
// without <partitions> would cover only the empty partition).
void criteria(std::ostringstream& x, const char* tag, const std::vector<std::string>& topics,
              const std::vector<std::string>& partitions) {
  if (topics.empty()) return;
  x << "        <" << tag << ">\n          <topics>";
  for (const auto& t : topics) x << "<topic>" << escape(t) << "</topic>";
  x << "</topics>\n          <partitions>";
  for (const auto& p : partitions) x << "<partition>" << escape(p) << "</partition>";
  x << "</partitions>\n        </" << tag << ">\n";
}

void checkTime(const std::string& t, const char* field) {
  static const std::regex iso(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d)");
  if (!std::regex_match(t, iso)) throw core::InputError(std::string(field) + ": '" + t + "' is not YYYY-MM-DDThh:mm:ss");
}

}  // namespace

std::string toString(Protection p) { return p == Protection::Sign ? "sign" : "encrypt"; }

Protection protectionFromString(std::string_view s, std::string_view what) {
  if (s == "sign") return Protection::Sign;
  if (s == "encrypt") return Protection::Encrypt;
  throw core::InputError(std::string(what) + ": '" + std::string(s) + "': want sign or encrypt");
}

std::string governanceXml(Protection protection) {
  const std::string meta = protection == Protection::Encrypt ? "ENCRYPT" : "SIGN";
  const std::string data = protection == Protection::Encrypt ? "ENCRYPT" : "NONE";
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
       "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
       "xsi:noNamespaceSchemaLocation=\"omg_shared_ca_governance.xsd\">\n"
       "  <domain_access_rules>\n    <domain_rule>\n"
    << domains("      ")
    << "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
       "      <enable_join_access_control>true</enable_join_access_control>\n"
       "      <discovery_protection_kind>" << meta << "</discovery_protection_kind>\n"
       "      <liveliness_protection_kind>" << meta << "</liveliness_protection_kind>\n"
       "      <rtps_protection_kind>SIGN</rtps_protection_kind>\n"
       "      <topic_access_rules>\n        <topic_rule>\n"
       "          <topic_expression>*</topic_expression>\n"
       "          <enable_discovery_protection>true</enable_discovery_protection>\n"
       "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
       "          <enable_read_access_control>true</enable_read_access_control>\n"
       "          <enable_write_access_control>true</enable_write_access_control>\n"
       "          <metadata_protection_kind>NONE</metadata_protection_kind>\n"
       "          <data_protection_kind>" << data << "</data_protection_kind>\n"
       "        </topic_rule>\n      </topic_access_rules>\n"
       "    </domain_rule>\n  </domain_access_rules>\n</dds>\n";
  return x.str();
}

std::string permissionsXml(std::string_view participantName, std::string_view subjectName, const Validity& validity) {
  const auto grant = accessGrant(participantName);
  if (!grant)
    throw core::InputError("participant '" + std::string(participantName) +
                           "': no access grant (robot<k>/<service>, world or audit)");
  checkTime(validity.not_before, "not_before");
  checkTime(validity.not_after, "not_after");
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
       "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
       "xsi:noNamespaceSchemaLocation=\"omg_shared_ca_permissions.xsd\">\n"
       "  <permissions>\n    <grant name=\"" << escape(participantName) << "\">\n"
    << "      <subject_name>" << escape(subjectName) << "</subject_name>\n"
    << "      <validity><not_before>" << validity.not_before << "</not_before><not_after>" << validity.not_after
    << "</not_after></validity>\n"
       "      <allow_rule>\n"
    << domains("        ");
  criteria(x, "publish", grant->publish, grant->partitions);
  criteria(x, "subscribe", grant->subscribe, grant->partitions);
  x << "      </allow_rule>\n      <default>DENY</default>\n    </grant>\n  </permissions>\n</dds>\n";
  return x.str();
}

}  // namespace visform::dds
