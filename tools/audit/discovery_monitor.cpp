#include "discovery_monitor.hpp"

#include <fastdds/rtps/builtin/data/ParticipantProxyData.h>
#include <fastdds/rtps/builtin/data/ReaderProxyData.h>
#include <fastdds/rtps/builtin/data/WriterProxyData.h>
#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastdds/rtps/reader/ReaderDiscoveryInfo.h>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>
#include <iostream>
#include <sstream>

#include "visform/dds/isolation.hpp"

namespace visform::audit {
namespace rtps = eprosima::fastrtps::rtps;

namespace {

template <class T>
std::string str(const T& v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

void DiscoveryMonitor::on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                                rtps::ParticipantDiscoveryInfo&& info) {
  std::lock_guard lock(mutex_);
  ++events_;
  auto& rec = participants_[str(info.info.m_guid.guidPrefix)];
  if (info.status == rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT ||
      info.status == rtps::ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT) {
    rec.name = info.info.m_participantName.to_string();
    rec.alive = true;
  } else {
    rec.alive = false;
  }
}

void DiscoveryMonitor::on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                              rtps::WriterDiscoveryInfo&& info) {
  if (info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER) return;
  const auto& d = info.info;
  addEndpoint({str(d.guid().guidPrefix), d.topicName().to_string(), d.typeName().to_string(), "writer",
               d.m_qos.m_partition.names()},
              str(d.guid()));
}

void DiscoveryMonitor::on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                               rtps::ReaderDiscoveryInfo&& info) {
  if (info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER) return;
  const auto& d = info.info;
  addEndpoint({str(d.guid().guidPrefix), d.topicName().to_string(), d.typeName().to_string(), "reader",
               d.m_qos.m_partition.names()},
              str(d.guid()));
}

void DiscoveryMonitor::onParticipantAuthentication(eprosima::fastdds::dds::DomainParticipant*,
                                                   rtps::ParticipantAuthenticationInfo&& info) {
  std::lock_guard lock(mutex_);
  ++events_;
  if (info.status == rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT)
    authorized_.insert(str(info.guid.guidPrefix));
  else
    ++refused_[str(info.guid.guidPrefix)];
}

void DiscoveryMonitor::addEndpoint(Endpoint e, std::string guid) {
  std::lock_guard lock(mutex_);
  ++events_;
  endpoints_[guid] = std::move(e);  // a QoS change replaces the record
}

std::vector<Violation> DiscoveryMonitor::violations() const {
  std::lock_guard lock(mutex_);
  std::vector<Violation> out;
  for (const auto& [guid, e] : endpoints_) {
    const auto p = participants_.find(e.participant_guid);
    // Endpoints are announced after their participant; an unknown owner is
    // judged by the name "?" (unrestricted) until its participant shows up.
    const std::string name = p != participants_.end() ? p->second.name : "?";
    const auto kind = e.kind == "writer" ? dds::EndpointKind::Writer : dds::EndpointKind::Reader;
    if (auto reason = dds::isolationViolation(name, e.topic, e.partitions, kind))
      out.push_back({name, e.topic, e.kind, *reason});
  }
  return out;
}

nlohmann::json DiscoveryMonitor::report() const {
  const auto v = violations();
  nlohmann::json j;
  j["clean"] = v.empty();
  j["violations"] = nlohmann::json::array();
  for (const auto& x : v)
    j["violations"].push_back({{"participant", x.participant}, {"topic", x.topic}, {"kind", x.kind},
                               {"reason", x.reason}});
  std::lock_guard lock(mutex_);
  j["participants"] = nlohmann::json::array();
  for (const auto& [prefix, rec] : participants_) {
    nlohmann::json writers = nlohmann::json::array(), readers = nlohmann::json::array();
    for (const auto& [guid, e] : endpoints_) {
      if (e.participant_guid != prefix) continue;
      (e.kind == "writer" ? writers : readers).push_back({{"topic", e.topic}, {"type", e.type},
                                                           {"partitions", e.partitions}});
    }
    j["participants"].push_back({{"name", rec.name}, {"guid_prefix", prefix}, {"alive", rec.alive},
                                 {"writers", writers}, {"readers", readers}});
  }
  j["refused"] = nlohmann::json::array();
  for (const auto& [prefix, n] : refused_) {
    const auto p = participants_.find(prefix);
    j["refused"].push_back({{"guid_prefix", prefix}, {"name", p != participants_.end() ? p->second.name : ""},
                            {"reason", "authentication or permissions failed"}, {"refusals", n}});
  }
  if (secure_)
    for (const auto& [prefix, rec] : participants_)
      if (!authorized_.contains(prefix) && !refused_.contains(prefix))
        j["refused"].push_back({{"guid_prefix", prefix}, {"name", rec.name}, {"reason", "never authenticated"},
                                {"refusals", 0}});
  return j;
}

std::size_t DiscoveryMonitor::events() const {
  std::lock_guard lock(mutex_);
  return events_;
}

}  // namespace visform::audit
