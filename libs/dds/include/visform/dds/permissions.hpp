// The DDS Security documents of a visform swarm (OMG DDS Security 1.1 §9.4.1),
// as plain XML for the launcher to sign (deploy/lib/visform_swarm/security.py,
// `openssl smime -sign`): one governance document for the domain, and one
// permissions document per participant, generated from its accessGrant
// (access.hpp), the rule the isolation audit applies.
#pragma once

#include <string>
#include <string_view>

namespace visform::dds {

// How RTPS messages and sample data are protected. Both protect discovery
// and liveliness and sign every RTPS message; Encrypt also encrypts the
// discovery data and every sample's payload.
enum class Protection { Sign, Encrypt };
std::string toString(Protection p);
// "sign" or "encrypt"; throws core::InputError naming `what` otherwise.
Protection protectionFromString(std::string_view s, std::string_view what);

// Domains the documents cover: every domain a visform run may use.
inline constexpr int kSecureDomainMin = 0;
inline constexpr int kSecureDomainMax = 232;

// Join access control on, unauthenticated participants refused, access
// control on every topic.
std::string governanceXml(Protection protection);

// Validity times as the permissions schema wants them: "YYYY-MM-DDThh:mm:ss" (UTC).
struct Validity {
  std::string not_before;
  std::string not_after;
};

// The grant of accessGrant(participantName) for the certificate whose subject
// is `subjectName` (RFC 2253, as `openssl x509 -noout -subject -nameopt RFC2253`
// prints it without "subject="); default DENY. Throws core::InputError when the
// name has no grant.
std::string permissionsXml(std::string_view participantName, std::string_view subjectName, const Validity& validity);

}  // namespace visform::dds
