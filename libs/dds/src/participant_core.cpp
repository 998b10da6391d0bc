#include "visform/dds/detail/participant_core.hpp"

#include "participant_impl.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <regex>
#include <string_view>

#include "visform/dds/error.hpp"
#include "visform/dds/rtps_room.hpp"
#include "visform/dds/tid_cache.hpp"

namespace visform::dds::detail {
namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

eprosima::fastrtps::Duration_t toDuration(std::chrono::nanoseconds d) {
  if (d.count() < 0) d = std::chrono::nanoseconds(0);
  const auto s = std::chrono::duration_cast<std::chrono::seconds>(d);
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(s.count()),
                                        static_cast<std::uint32_t>((d - s).count()));
}

namespace {

void applyTransport(fdds::DomainParticipantQos& qos, const TransportOptions& t) {
  // Builtin transports would add UDPv4 on every interface (multicast leaving
  // the machine): never (PLATFORM-NOTES, docs/architecture.md §6).
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports.clear();
  // VISFORM_DDS_SHM=0: UDP only. The launcher sets it for a process it
  // starts again after a fault: a new process that pushes to a peer's
  // shared-memory port a SIGKILLed one left broken ("SHM Port ... failure:
  // the port is marked as not ok!") was at times never matched by the world.
  const char* shm_env = std::getenv("VISFORM_DDS_SHM");
  const bool use_shm = t.shared_memory && !(shm_env != nullptr && std::string_view(shm_env) == "0");
  if (use_shm) {
    auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
    shm->segment_size(t.shm_segment_size);
    shm->max_message_size(t.shm_segment_size);
    qos.transport().user_transports.push_back(shm);
  }
  if (t.udp) {
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList = t.udp_whitelist;
    udp->maxMessageSize = t.udp_max_message_size;
    udp->sendBufferSize = t.udp_socket_buffer;
    udp->receiveBufferSize = t.udp_socket_buffer;
    qos.transport().user_transports.push_back(udp);
  }
  if (qos.transport().user_transports.empty()) throw DdsError("no transport enabled");
  if (t.receive_over_udp && !t.udp) throw DdsError("receive_over_udp needs the UDPv4 transport");
}

}  // namespace

// A free UDP port on `ip` for the readers of a receive_over_udp participant.
// Fast DDS fills in port 0 only in participant-wide locator lists, so probe
// one (bind to port 0, read it back); readers bind it right after.
eprosima::fastrtps::rtps::Locator_t freeUdpLocator(const std::string& ip) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) throw DdsError(std::string("socket: ") + std::strerror(errno));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = 0;
  ::inet_pton(AF_INET, ip.c_str(), &a.sin_addr);
  socklen_t len = sizeof a;
  const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
                  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0;
  const int err = errno;
  ::close(fd);
  if (!ok) throw DdsError("no free UDP port on " + ip + ": " + std::strerror(err));
  eprosima::fastrtps::rtps::Locator_t loc;
  loc.kind = LOCATOR_KIND_UDPv4;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(loc, ip);
  loc.port = ntohs(a.sin_port);
  return loc;
}

namespace {

// The participant profile of an XML file marked is_default_profile="true",
// else its only participant profile. (Fast DDS 2.9 does not make a file
// loaded with load_XML_profiles_file the factory default, and profile names
// are global per process, so each file names its profile differently.)
std::string defaultParticipantProfile(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw DdsError("cannot read XML profile file '" + file + "'");
  const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  static const std::regex tag(R"re(<participant\s[^>]*>)re");
  static const std::regex nameAttr(R"re(profile_name\s*=\s*"([^"]+)")re");
  std::vector<std::string> all, defaults;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), tag); it != std::sregex_iterator(); ++it) {
    const std::string t = it->str();
    std::smatch m;
    if (!std::regex_search(t, m, nameAttr)) continue;
    all.push_back(m[1]);
    if (std::regex_search(t, std::regex(R"re(is_default_profile\s*=\s*"true")re"))) defaults.push_back(m[1]);
  }
  if (defaults.size() == 1) return defaults.front();
  if (defaults.empty() && all.size() == 1) return all.front();
  throw DdsError("'" + file + "': needs exactly one participant profile with is_default_profile=\"true\"");
}

// VISFORM_DDS_LOG=warning|info: Fast DDS's own log on stderr (default:
// errors only), for transport trouble such as shared-memory ports found dead.
void applyLogLevel() {
  const char* v = std::getenv("VISFORM_DDS_LOG");
  if (v == nullptr || *v == '\0') return;
  const std::string level = v;
  if (level == "warning")
    fdds::Log::SetVerbosity(fdds::Log::Warning);
  else if (level == "info")
    fdds::Log::SetVerbosity(fdds::Log::Info);
  else if (level == "error")
    fdds::Log::SetVerbosity(fdds::Log::Error);
  else
    throw DdsError("VISFORM_DDS_LOG='" + level + "': use error, warning or info");
}

// Secure participants take all discovery and handshake traffic on one UDP
// unicast port: one receive thread. Fast DDS 2.9.1's SecurityManager matches
// a newly discovered participant's handshake endpoints through shared
// temporary proxy objects without a lock (fixed in 2.9.2, eProsima/Fast-DDS
// #3373, not in Debian 12), and the default locators (multicast and unicast,
// shared memory and UDP: four receive threads) let two discoveries race
// there: a pair then never authenticates. With 15 robots started at once, 16
// pairs never authenticated in 90 s with the default locators, none with one
// port (docs/security.md). Without multicast, peers are found by initial
// peers on the same address: participant ids 0..range-1
// (VISFORM_INITIAL_PEERS_RANGE, which the launcher sets to the run's process
// count plus a margin; default 64).
void secureDiscovery(fdds::DomainParticipantQos& qos, const ParticipantOptions& o) {
  auto& b = qos.wire_protocol().builtin;
  if (!b.metatrafficUnicastLocatorList.empty() || !b.metatrafficMulticastLocatorList.empty()) return;
  std::string ip;
  eprosima::fastdds::rtps::UDPv4TransportDescriptor* udp = nullptr;
  for (auto& d : qos.transport().user_transports)
    if ((udp = dynamic_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor*>(d.get())) != nullptr) break;
  if (udp == nullptr) return;  // shared memory only: one transport already
  ip = !udp->interfaceWhiteList.empty() ? udp->interfaceWhiteList.front() : std::string("127.0.0.1");
  eprosima::fastrtps::rtps::Locator_t loc;
  loc.kind = LOCATOR_KIND_UDPv4;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(loc, ip);
  loc.port = 0;  // the participant id's metatraffic port
  b.metatrafficUnicastLocatorList.push_back(loc);
  if (b.initialPeersList.empty()) b.initialPeersList.push_back(loc);  // a profile keeps its own
  const char* range = std::getenv("VISFORM_INITIAL_PEERS_RANGE");
  const int n = range != nullptr ? std::atoi(range) : 0;
  if (o.profile_file.empty() || n > 0) udp->maxInitialPeersRange = static_cast<std::uint32_t>(n > 0 ? n : 64);
}

fdds::DomainParticipantQos participantQos(const ParticipantOptions& o) {
  applyLogLevel();
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos = factory->get_default_participant_qos();
  if (!o.profile_file.empty()) {
    const std::string profile = defaultParticipantProfile(o.profile_file);
    if (factory->load_XML_profiles_file(o.profile_file) != ReturnCode_t::RETCODE_OK)
      throw DdsError("cannot load XML profile file '" + o.profile_file + "'");
    if (factory->get_participant_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
      throw DdsError("'" + o.profile_file + "': cannot use participant profile '" + profile + "'");
    if (qos.transport().use_builtin_transports)
      throw DdsError("'" + o.profile_file + "': profile '" + profile +
                     "' keeps the builtin transports (multicast on every interface); "
                     "set useBuiltinTransports false");
  } else {
    applyTransport(qos, o.transport);
  }
  qos.name(o.name);
  if (!o.security_dir.empty()) {
    // Not propagated: a propagated property is announced to every peer, the
    // private key's path included.
    for (const auto& [key, value] : securityProperties(o.security_dir))
      qos.properties().properties().emplace_back(key, value, false);
  }
  if (!o.security_dir.empty()) secureDiscovery(qos, o);
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.leaseDuration = toDuration(o.lease);
  discovery.leaseDuration_announcementperiod = toDuration(o.announcement_period);
  return qos;
}

// The first whitelisted address of the profile's first UDPv4 transport;
// empty when it has none (then readers keep the participant's locators).
std::string profileUdpAddress(const fdds::DomainParticipantQos& qos) {
  for (const auto& d : qos.transport().user_transports)
    if (const auto* udp = dynamic_cast<const eprosima::fastdds::rtps::UDPv4TransportDescriptor*>(d.get()))
      if (!udp->interfaceWhiteList.empty()) return udp->interfaceWhiteList.front();
  return {};
}

fdds::PartitionQosPolicy partitionPolicy(const std::vector<std::string>& partitions) {
  fdds::PartitionQosPolicy p;
  for (const auto& name : partitions) p.push_back(name.c_str());
  return p;
}

}  // namespace

ParticipantCore::ParticipantCore(const ParticipantOptions& options, fdds::DomainParticipantListener* listener)
    : impl_(std::make_unique<Impl>()) {
  [[maybe_unused]] static const bool tid_cache = tidCacheActive();  // links tid_cache.cpp in (see there)
  impl_->name = options.name;
  impl_->domain = options.domain;
  impl_->partitions = options.partitions;
  // Before the participant sends anything: its messages keep room for the
  // RTPS protection (rtps_room.cpp; without it a 2.9.1 process can abort).
  if (!options.security_dir.empty() && !enableRtpsRoom())
    std::fprintf(stderr, "visform: warning: %s: Fast DDS RTPS protection room not bound (rtps_room.cpp)\n",
                 options.name.c_str());
  const auto mask = listener != nullptr ? fdds::StatusMask::all() : fdds::StatusMask::none();
  const fdds::DomainParticipantQos qos = participantQos(options);
  impl_->participant = fdds::DomainParticipantFactory::get_instance()->create_participant(
      static_cast<fdds::DomainId_t>(options.domain), qos, listener, mask);
  if (impl_->participant == nullptr)
    throw DdsError("cannot create participant '" + options.name + "' on domain " + std::to_string(options.domain));
  const auto& t = options.transport;
  // With an XML profile the readers' own ports go on the profile's UDP
  // address: a reader whose onData callback waits for another reader's
  // samples (the controller's odometry for its observations) must not share
  // their receive thread, or it waits out its whole timeout (multi-host
  // profiles are UDP only).
  const std::string ip = !options.profile_file.empty() ? profileUdpAddress(qos)
                         : t.udp_whitelist.empty()     ? std::string("127.0.0.1")
                                                       : t.udp_whitelist.front();
  if (t.receive_over_udp && !ip.empty()) {
    if (t.receive_thread_per_reader)
      impl_->reader_udp_address = ip;
    else
      impl_->reader_unicast.push_back(freeUdpLocator(ip));
  }
}

ParticipantCore::~ParticipantCore() {
  impl_->participant->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(impl_->participant);
}

const std::string& ParticipantCore::name() const { return impl_->name; }
int ParticipantCore::domain() const { return impl_->domain; }
const std::vector<std::string>& ParticipantCore::defaultPartitions() const { return impl_->partitions; }
fdds::DomainParticipant* ParticipantCore::participant() const { return impl_->participant; }

fdds::Topic* ParticipantCore::Impl::topic(const std::string& topicName, fdds::TopicDataType* newType) {
  std::lock_guard lock(mutex);
  fdds::TypeSupport type(newType);  // owns newType from here on
  const std::string typeName = type.get_type_name();
  if (participant->find_type(typeName).empty()) {
    if (type.register_type(participant) != ReturnCode_t::RETCODE_OK)
      throw DdsError(name + ": cannot register type " + typeName);
  }
  if (auto* existing = participant->lookup_topicdescription(topicName)) {
    auto* t = dynamic_cast<fdds::Topic*>(existing);
    if (t == nullptr || t->get_type_name() != typeName)
      throw DdsError(name + ": topic " + topicName + " already exists with type " + existing->get_type_name());
    return t;
  }
  auto* t = participant->create_topic(topicName, typeName, fdds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw DdsError(name + ": cannot create topic " + topicName);
  return t;
}

fdds::Publisher* ParticipantCore::Impl::publisher(const std::vector<std::string>& names) {
  std::lock_guard lock(mutex);
  if (auto it = publishers.find(names); it != publishers.end()) return it->second;
  fdds::PublisherQos qos = participant->get_default_publisher_qos();
  qos.partition() = partitionPolicy(names);
  auto* p = participant->create_publisher(qos);
  if (p == nullptr) throw DdsError(name + ": cannot create publisher");
  publishers.emplace(names, p);
  return p;
}

fdds::Subscriber* ParticipantCore::Impl::subscriber(const std::vector<std::string>& names) {
  std::lock_guard lock(mutex);
  if (auto it = subscribers.find(names); it != subscribers.end()) return it->second;
  fdds::SubscriberQos qos = participant->get_default_subscriber_qos();
  qos.partition() = partitionPolicy(names);
  auto* sub = participant->create_subscriber(qos);
  if (sub == nullptr) throw DdsError(name + ": cannot create subscriber");
  subscribers.emplace(names, sub);
  return sub;
}

namespace {

template <class EntityQos>
void applyEndpoint(EntityQos& q, const Qos& qos) {
  q.reliability().kind = qos.reliability == Qos::Reliability::Reliable ? fdds::RELIABLE_RELIABILITY_QOS
                                                                        : fdds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind = qos.durability == Qos::Durability::TransientLocal ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS
                                                                          : fdds::VOLATILE_DURABILITY_QOS;
  // No data-sharing delivery: its /dev/shm segments outlive a kill -9'd
  // process (fastdds shm clean does not remove them); SHM transport remains.
  q.data_sharing().off();
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = qos.depth;
  if (qos.liveliness_lease.count() > 0) {
    // Manual by topic: each write asserts the writer, and only its matched
    // readers track the lease. Automatic liveliness is asserted by every
    // participant's built-in WLP writer to every other participant (N²
    // messages, each a thread wake) though no one reads the status topic in
    // a swarm. It also tells more: a service whose loop stalls looks dead,
    // not only one whose process died.
    q.liveliness().kind = fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
    q.liveliness().lease_duration = toDuration(qos.liveliness_lease);
    q.liveliness().announcement_period = toDuration(qos.liveliness_lease / 2);
  }
}

}  // namespace

fdds::DataWriterQos writerQos(const Qos& qos) {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  applyEndpoint(q, qos);
  // Synchronous publication carries 921 KB frames fine (PLATFORM-NOTES).
  q.publish_mode().kind = fdds::SYNCHRONOUS_PUBLISH_MODE;
  // NACK suppression 200 ms instead of 0. Fast DDS starts a writer's
  // suppression timer when it sends a sample, unless the timer is already
  // running; with a zero duration it never is, so each reliable write would
  // wake the event thread (ResourceEvent::notify from
  // ReaderProxy::from_unsent_to_status). 200 ms outlasts the wall time
  // between a big swarm's frames, so the timer keeps running. A NACK within
  // 200 ms of a sample's first sending is ignored; the next heartbeat asks
  // again.
  q.reliable_writer_qos().times.nackSupressionDuration =
      toDuration(std::chrono::milliseconds(qos.prompt_repair ? 0 : 200));
  if (qos.heartbeat_period.count() > 0)
    q.reliable_writer_qos().times.heartbeatPeriod = toDuration(qos.heartbeat_period);
  return q;
}

fdds::DataReaderQos readerQos(const Qos& qos) {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  applyEndpoint(q, qos);
  // Heartbeat response after 50 ms instead of 5: a reliable KEEP_LAST writer
  // piggybacks a heartbeat on every sample, and each one started the
  // reader's response timer anew (an event-thread wake to arm it, another
  // when it fired, then an ACKNACK). With 50 ms, heartbeats of the next
  // samples find it running, and one ACKNACK answers them all; a lost sample
  // is asked for 50 ms later.
  q.reliable_reader_qos().times.heartbeatResponseDelay =
      toDuration(std::chrono::milliseconds(qos.prompt_repair ? 5 : 50));
  return q;
}

}  // namespace visform::dds::detail
