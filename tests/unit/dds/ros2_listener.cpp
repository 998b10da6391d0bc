// visform-ros2-listener (tests only): a participant built as rmw_fastrtps
// builds one for `ros2 topic echo <topic> --qos-reliability best_effort`: the
// factory's default QoS (loaded from FASTDDS_DEFAULT_PROFILES_FILE, as in a
// ROS 2 node), one subscriber with the default subscriber QoS, a topic known
// by its ROS 2 type name only, and a best-effort reader. Prints the number of
// odometry samples received within the given seconds and the last one's v.
//
//   visform-ros2-listener <domain> <topic> <seconds>
#include <nav_msgs/msg/OdometryPubSubTypes.h>

#include <chrono>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <iostream>
#include <string>
#include <thread>

namespace fdds = eprosima::fastdds::dds;

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: visform-ros2-listener <domain> <topic> <seconds>\n";
    return 2;
  }
  const int domain = std::stoi(argv[1]);
  const std::string topic_name = argv[2];
  const double seconds = std::stod(argv[3]);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* participant =
      factory->create_participant(domain, fdds::PARTICIPANT_QOS_DEFAULT);
  if (participant == nullptr) {
    std::cerr << "visform-ros2-listener: no participant\n";
    return 1;
  }
  fdds::TypeSupport type(new nav_msgs::msg::dds_::Odometry_PubSubType());
  type.register_type(participant);  // under its ROS 2 name, nav_msgs::msg::dds_::Odometry_
  fdds::Topic* topic =
      participant->create_topic(topic_name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::Subscriber* subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataReaderQos rq = subscriber->get_default_datareader_qos();
  rq.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  fdds::DataReader* reader = subscriber->create_datareader(topic, rq);
  int received = 0;
  double last_v = 0.0;
  const auto end = std::chrono::steady_clock::now() +
                   std::chrono::milliseconds(static_cast<int>(seconds * 1000));
  while (std::chrono::steady_clock::now() < end) {
    nav_msgs::msg::dds_::Odometry_ m;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      ++received;
      last_v = m.twist().twist().linear().x();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::cout << "received " << received << " v " << last_v << std::endl;
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return 0;
}
