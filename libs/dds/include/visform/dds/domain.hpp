// Domain id and transport settings shared by every visform participant.
//
// Default (no environment): shared memory + UDPv4 restricted to 127.0.0.1,
// builtin transports off, so no DDS packet leaves the machine (docs/architecture.md §6).
// deploy/profiles/localhost.xml is the same configuration as an XML profile.
// Environment:
//   VISFORM_DOMAIN       domain id (default 42; tests pick their own)
//   VISFORM_DDS_PROFILE  path of a Fast DDS XML file whose default participant
//                        profile (is_default_profile="true") replaces the
//                        in-code transport (e.g. deploy/profiles/udp_only.xml
//                        for multi-host). A profile that keeps the builtin
//                        transports is refused.
//   VISFORM_DDS_SECURITY folder of this process's DDS Security files (secure
//                        mode, docs/security.md): identity_ca.pem, cert.pem,
//                        key.pem, permissions_ca.pem, governance.p7s,
//                        permissions.p7s, as `deploy/swarm keys` writes them.
//   VISFORM_DDS_LOSSY    1: the links may lose packets (deploy/swarm sets it
//                        for multi-host runs): frames and pan go reliable with
//                        prompt repair (qos::image, qos::pan).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace visform::dds {

inline constexpr int kDefaultDomain = 42;

// VISFORM_DOMAIN or kDefaultDomain; throws core::InputError when set but not
// an integer in [0, 232].
int domainFromEnv();
// VISFORM_DDS_LOSSY: 1 true, 0 or unset false; throws core::InputError otherwise.
bool lossyLinksFromEnv();

struct TransportOptions {
  bool shared_memory = true;
  bool udp = true;
  std::vector<std::string> udp_whitelist{"127.0.0.1"};
  // 8 MB holds several 921 KB rgb8 frames in flight (PLATFORM-NOTES).
  std::uint32_t shm_segment_size = 8u * 1024u * 1024u;
  std::uint32_t udp_max_message_size = 65500;  // fragments carry large samples
  std::uint32_t udp_socket_buffer = 4u * 1024u * 1024u;
  // The participant's readers receive over UDPv4 only (on one port of
  // their own), while its writers still send over shared memory and
  // discovery keeps its default locators. A process killed while it pushes
  // into a peer's SHM port dies holding that port's lock: Fast DDS 2.9 then
  // stalls the peer's reception for about a second until it rebuilds the
  // port. The world, which every robot's services send to, receives this
  // way, so one robot's kill -9 cannot stall the swarm. (Per reader, not in
  // the participant's default locators: without a default SHM locator Fast
  // DDS 2.9 also *sends* over UDP only, every frame in 64 KB fragments.)
  // Needs udp; with an XML profile: on the first whitelisted address of its
  // UDPv4 transport (a profile without one: ignored).
  bool receive_over_udp = false;
  // With receive_over_udp: a UDP port, so a Fast DDS receive thread, per reader
  // instead of one for all of them, so that one reader's onData callback
  // may wait for another reader's samples.
  bool receive_thread_per_reader = false;
};

struct ParticipantOptions {
  std::string name;                 // e.g. "robot1/vision", "world", "audit"
  std::vector<std::string> partitions;  // default partitions of endpoints
  int domain = kDefaultDomain;
  // Participant lease: a kill -9'd peer is dropped after this, not Fast
  // DDS's 20 s (PLATFORM-NOTES). Every participant sends its announcement to
  // every other one (N², each a thread wake in every process), so they come
  // every 3 s rather than every second. Nothing in
  // the swarm waits for the lease: the world declares a robot dead by its
  // command timeout, the launcher sees a process end by its exit.
  std::chrono::milliseconds lease{10000};
  std::chrono::milliseconds announcement_period{3000};
  TransportOptions transport;
  std::string profile_file;          // XML file; empty = in-code transport
  // DDS Security (PKI-DH, Access-Permissions, AES-GCM-GMAC) from this
  // folder's files (VISFORM_DDS_SECURITY); empty = no security. Works with
  // either transport setting.
  std::string security_dir;
};

// The dds.sec.* participant properties of a security folder (file:// URIs of
// absolute paths, the form Fast DDS 2.9 accepts), in the order set. Throws
// core::InputError when the folder or one of its files is missing.
std::vector<std::pair<std::string, std::string>> securityProperties(const std::string& securityDir);

// Options for a robot service: name "robot<k>/<service>", partition
// "robot<k>", domain and profile from the environment.
ParticipantOptions robotOptions(int robot, const std::string& service);
// Options for a non-robot participant (world, audit, recorder, tools).
ParticipantOptions namedOptions(const std::string& name, std::vector<std::string> partitions);

}  // namespace visform::dds
