// visform-rogue: a participant that tries what a misbehaving process would:
// read or write any robot's topics, with or without (or with bad) DDS Security
// credentials. It talks Fast DDS directly (not through libs/dds's endpoint
// layer, which would refuse nothing), reports what it achieved as one JSON
// line, and exits 0 whatever DDS did (2 on a bad command line).
//
//   visform-rogue --name robot1/vision --security keys/robot1/vision --partition robot2
//                 --read rt/robot2/camera/image_raw --write rt/robot2/cmd_vel --duration 10
//
// Written samples carry known bytes (kMarker in images, kTwistX in twists) so
// that a capture can look for them (security_capture_test.py).
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/rtps/builtin/data/ReaderProxyData.h>
#include <fastdds/rtps/builtin/data/WriterProxyData.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <geometry_msgs/msg/TwistStampedPubSubTypes.h>
#include <nav_msgs/msg/OdometryPubSubTypes.h>
#include <rosgraph_msgs/msg/ClockPubSubTypes.h>
#include <sensor_msgs/msg/ImagePubSubTypes.h>
#include <visform/msg/ObservationsPubSubTypes.h>
#include <visform/msg/PanPubSubTypes.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <functional>
#include <iostream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "visform/dds/domain.hpp"

namespace visform::rogue {
namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

constexpr const char* kMarker = "VISFORM-ROGUE-MARKER-";
constexpr double kTwistX = 1234.5678125;  // exact in binary: its 8 bytes are searchable

struct Discovery : fdds::DomainParticipantListener {
  std::mutex m;
  rtps::GuidPrefix_t self;  // its own endpoints are discovered too: not counted
  std::set<std::string> participants;
  std::set<std::string> topics;  // of the endpoints discovered
  std::atomic<int> endpoints{0}, authorized{0}, unauthorized{0};
  void on_participant_discovery(fdds::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status == rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) {
      std::lock_guard l(m);
      participants.insert(info.info.m_participantName.to_string());
    }
  }
  void on_publisher_discovery(fdds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override {
    if (info.status != rtps::WriterDiscoveryInfo::DISCOVERED_WRITER || info.info.guid().guidPrefix == self) return;
    ++endpoints;
    std::lock_guard l(m);
    topics.insert(info.info.topicName().to_string());
  }
  void on_subscriber_discovery(fdds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) override {
    if (info.status != rtps::ReaderDiscoveryInfo::DISCOVERED_READER || info.info.guid().guidPrefix == self) return;
    ++endpoints;
    std::lock_guard l(m);
    topics.insert(info.info.topicName().to_string());
  }
  void onParticipantAuthentication(fdds::DomainParticipant*, rtps::ParticipantAuthenticationInfo&& info) override {
    (info.status == rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT ? authorized : unauthorized)++;
  }
};

// One endpoint the rogue tried to make.
struct Attempt {
  std::string topic;
  bool created = false;
  int matched_max = 0;
  std::atomic<long> samples{0};  // read or written
  fdds::DataReader* reader = nullptr;
  fdds::DataWriter* writer = nullptr;
  std::function<bool()> write;   // writers: one sample
};

struct Counter : fdds::DataReaderListener {
  std::function<int(fdds::DataReader*)> take;
  Attempt* a = nullptr;
  void on_data_available(fdds::DataReader* r) override { a->samples += take(r); }
};

template <class Msg>
int takeAll(fdds::DataReader* r) {
  Msg m;
  fdds::SampleInfo info;
  int n = 0;
  while (r->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK)
    if (info.valid_data) ++n;
  return n;
}

sensor_msgs::msg::dds_::Image_ image() {
  sensor_msgs::msg::dds_::Image_ m;
  m.height(48);
  m.width(64);
  m.encoding("mono8");
  m.step(64);
  const std::string marker(kMarker);
  std::vector<std::uint8_t> data(48 * 64);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<std::uint8_t>(marker[i % marker.size()]);
  m.data(data);
  return m;
}

geometry_msgs::msg::dds_::TwistStamped_ twist() {
  geometry_msgs::msg::dds_::TwistStamped_ m;
  m.twist().linear().x(kTwistX);
  return m;
}

struct Rogue {
  fdds::DomainParticipant* p = nullptr;
  fdds::Publisher* pub = nullptr;
  fdds::Subscriber* sub = nullptr;
  std::vector<std::unique_ptr<Attempt>> attempts;
  std::vector<std::unique_ptr<Counter>> counters;
  std::vector<std::unique_ptr<fdds::TopicDataType>> keep;

  template <class PubSub, class Msg>
  void endpoint(Attempt& a, bool write, std::function<Msg()> make) {
    fdds::TypeSupport type(new PubSub());
    type.register_type(p);
    auto* topic = dynamic_cast<fdds::Topic*>(p->lookup_topicdescription(a.topic));
    if (topic == nullptr) topic = p->create_topic(a.topic, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr) return;
    if (write) {
      fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
      q.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
      q.data_sharing().off();
      a.writer = pub->create_datawriter(topic, q);
      a.created = a.writer != nullptr;
      if (a.created)
        a.write = [w = a.writer, make] {
          Msg m = make();
          return w->write(&m);
        };
    } else {
      fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
      q.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
      q.data_sharing().off();
      auto c = std::make_unique<Counter>();
      c->take = takeAll<Msg>;
      c->a = &a;
      a.reader = sub->create_datareader(topic, q, c.get());
      a.created = a.reader != nullptr;
      counters.push_back(std::move(c));
    }
  }

  void add(const std::string& topicName, bool write) {
    attempts.push_back(std::make_unique<Attempt>());
    Attempt& a = *attempts.back();
    a.topic = topicName;
    const auto ends = [&](const std::string& s) { return topicName.ends_with(s); };
    namespace gm = geometry_msgs::msg::dds_;
    if (ends("/camera/image_raw"))
      endpoint<sensor_msgs::msg::dds_::Image_PubSubType, sensor_msgs::msg::dds_::Image_>(a, write, image);
    else if (ends("/cmd_vel"))
      endpoint<gm::TwistStamped_PubSubType, gm::TwistStamped_>(a, write, twist);
    else if (topicName == "rt/clock")
      endpoint<rosgraph_msgs::msg::dds_::Clock_PubSubType, rosgraph_msgs::msg::dds_::Clock_>(
          a, write, [] { return rosgraph_msgs::msg::dds_::Clock_(); });
    else if (ends("/odom"))
      endpoint<nav_msgs::msg::dds_::Odometry_PubSubType, nav_msgs::msg::dds_::Odometry_>(
          a, write, [] { return nav_msgs::msg::dds_::Odometry_(); });
    else if (ends("/camera/pan") || ends("/camera/pan_cmd"))
      endpoint<visform::msg::PanPubSubType, visform::msg::Pan>(a, write, [] { return visform::msg::Pan(); });
    else
      endpoint<visform::msg::ObservationsPubSubType, visform::msg::Observations>(
          a, write, [] { return visform::msg::Observations(); });
  }
};

// How many of its own endpoints of the other kind are on a's topic.
int ownOpposite(const Rogue& r, const Attempt& a) {
  int n = 0;
  for (const auto& b : r.attempts)
    if (b->topic == a.topic && ((a.reader != nullptr && b->writer != nullptr) ||
                                (a.writer != nullptr && b->reader != nullptr)))
      ++n;
  return n;
}

fdds::DomainParticipantQos participantQos(const std::string& name, const std::string& profile,
                                          const std::string& security) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos = factory->get_default_participant_qos();
  if (!profile.empty()) {
    if (factory->load_XML_profiles_file(profile) != ReturnCode_t::RETCODE_OK ||
        factory->get_participant_qos_from_profile("rogue", qos) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error(profile + ": no participant profile 'rogue'");
  } else {  // the project's localhost-only transports (PLATFORM-NOTES)
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList = {"127.0.0.1"};
    qos.transport().user_transports.push_back(udp);
  }
  qos.name(name);
  if (!security.empty())
    for (const auto& [k, v] : dds::securityProperties(security)) qos.properties().properties().emplace_back(k, v);
  return qos;
}

int run(int argc, char** argv) {
  CLI::App app("visform-rogue: a participant that tries to read and write robot topics (security tests)");
  std::string name = "rogue", security, profile;
  std::vector<std::string> partitions, reads, writes;
  double duration = 10, rate = 50;
  app.add_option("--name", name, "participant name");
  app.add_option("--security", security, "DDS Security folder (cert.pem, key.pem, ...); none: no credentials");
  app.add_option("--profile", profile, "Fast DDS XML file with participant profile 'rogue' (default: localhost)");
  app.add_option("--partition", partitions, "endpoint partition (repeatable)");
  app.add_option("--read", reads, "topic to read (repeatable)");
  app.add_option("--write", writes, "topic to write (repeatable)");
  app.add_option("--duration", duration, "seconds to try");
  app.add_option("--rate", rate, "writes per second");
  CLI11_PARSE(app, argc, argv);

  nlohmann::json out{{"name", name}, {"secure", !security.empty()}};
  Discovery disc;
  Rogue r;
  int domain = 0;
  try {
    domain = dds::domainFromEnv();
    r.p = fdds::DomainParticipantFactory::get_instance()->create_participant(
        static_cast<fdds::DomainId_t>(domain), participantQos(name, profile, security), &disc,
        // without data_on_readers, which would take the readers' on_data_available
        fdds::StatusMask::all() >> fdds::StatusMask::data_on_readers());
    if (r.p != nullptr) disc.self = r.p->guid().guidPrefix;
  } catch (const std::exception& e) {
    out["error"] = e.what();
  }
  out["domain"] = domain;
  out["participant_created"] = r.p != nullptr;
  if (r.p == nullptr && !out.contains("error")) out["error"] = "DDS refused to create the participant (its own credentials)";
  if (r.p != nullptr) {
    fdds::PublisherQos pq = fdds::PUBLISHER_QOS_DEFAULT;
    fdds::SubscriberQos sq = fdds::SUBSCRIBER_QOS_DEFAULT;
    for (const auto& n : partitions) {
      pq.partition().push_back(n.c_str());
      sq.partition().push_back(n.c_str());
    }
    r.pub = r.p->create_publisher(pq);
    r.sub = r.p->create_subscriber(sq);
    for (const auto& t : reads) r.add(t, false);
    for (const auto& t : writes) r.add(t, true);
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(duration);
    const auto period = std::chrono::duration<double>(1.0 / rate);
    while (std::chrono::steady_clock::now() < end) {
      for (auto& a : r.attempts) {
        // Its own reader and writer of a topic match each other: not counted.
        const int own = ownOpposite(r, *a);
        if (a->reader != nullptr) {
          fdds::SubscriptionMatchedStatus s;
          a->reader->get_subscription_matched_status(s);
          a->matched_max = std::max(a->matched_max, s.current_count - own);
        }
        if (a->writer != nullptr) {
          fdds::PublicationMatchedStatus s;
          a->writer->get_publication_matched_status(s);
          a->matched_max = std::max(a->matched_max, s.current_count - own);
          if (s.current_count - own > 0 && a->write()) ++a->samples;
        }
      }
      std::this_thread::sleep_for(period);
    }
  }
  nlohmann::json rd = nlohmann::json::array(), wr = nlohmann::json::array();
  for (std::size_t i = 0; i < r.attempts.size(); ++i) {
    const auto& a = *r.attempts[i];
    nlohmann::json j{{"topic", a.topic}, {"created", a.created}, {"matched_max", a.matched_max},
                     {"samples", a.samples.load()}};
    (i < reads.size() ? rd : wr).push_back(j);
  }
  out["readers"] = rd;
  out["writers"] = wr;
  {
    std::lock_guard l(disc.m);
    out["participants_discovered"] = disc.participants;
    out["endpoint_topics"] = disc.topics;
  }
  out["endpoints_discovered"] = disc.endpoints.load();
  out["authorized"] = disc.authorized.load();
  out["unauthorized"] = disc.unauthorized.load();
  if (r.p != nullptr) {
    r.p->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(r.p);
  }
  std::cout << out.dump() << std::endl;
  return 0;
}

}  // namespace visform::rogue

int main(int argc, char** argv) { return visform::rogue::run(argc, argv); }
