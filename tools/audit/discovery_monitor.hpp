// Records every participant and endpoint that DDS discovery reports on the
// domain and judges each endpoint with dds::isolationViolation.
#pragma once

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <map>
#include <mutex>
#include <set>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace visform::audit {

struct Endpoint {
  std::string participant_guid;  // GUID prefix of the owning participant
  std::string topic;
  std::string type;
  std::string kind;  // "writer" | "reader"
  std::vector<std::string> partitions;
};

struct Violation {
  std::string participant;
  std::string topic;
  std::string kind;
  std::string reason;
};

class DiscoveryMonitor : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  // secure: the audit authenticates its peers, and a participant it
  // discovered but never authorized counts as refused (a foreign CA is
  // turned away before any handshake, with no authentication callback).
  explicit DiscoveryMonitor(bool secure = false) : secure_(secure) {}
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
  void on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant*,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override;
  // Secure mode: a participant whose authentication failed (no credentials,
  // a foreign CA, an expired certificate, permissions not signed by the
  // swarm's CA) is recorded as refused.
  void onParticipantAuthentication(eprosima::fastdds::dds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override;

  // Violations so far; an endpoint counts once even if it later went away.
  std::vector<Violation> violations() const;
  // {"clean", "violations": [...], "participants": [...], "refused": [...]} (tools/audit/README).
  nlohmann::json report() const;
  // Number of discovery events so far (to write the report only on change).
  std::size_t events() const;

 private:
  struct ParticipantRecord {
    std::string name;
    bool alive = true;
  };
  void addEndpoint(Endpoint e, std::string guid);

  mutable std::mutex mutex_;
  std::map<std::string, ParticipantRecord> participants_;  // by GUID prefix
  std::map<std::string, Endpoint> endpoints_;              // by endpoint GUID
  std::map<std::string, int> refused_;                     // GUID prefix -> refusals
  std::set<std::string> authorized_;                       // GUID prefixes
  bool secure_ = false;
  std::size_t events_ = 0;
};

}  // namespace visform::audit
