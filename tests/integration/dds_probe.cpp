// visform-dds-probe: a participant with chosen name, partition and endpoints
// (type visform::msg::Observations), for integration tests of the audit and
// the launcher. Stays up for --duration seconds or until SIGINT/SIGTERM.
//
//   visform-dds-probe --name robot2/vision --partition robot2
//       --read rt/robot1/observations --write rt/robot2/observations --duration 3
#include <visform/msg/ObservationsPubSubTypes.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <iostream>

#include "visform/dds/participant.hpp"
#include "visform/dds/shutdown_signal.hpp"

namespace visform {

int runProbe(int argc, char** argv) {
  CLI::App app("visform-dds-probe: a DDS participant with chosen endpoints (tests)");
  std::string name;
  std::vector<std::string> partitions, reads, writes;
  double duration = 5;
  bool ignoreTerm = false;
  app.add_option("--name", name, "participant name")->required();
  app.add_option("--partition", partitions, "endpoint partition (repeatable)");
  app.add_option("--read", reads, "topic to read (repeatable)");
  app.add_option("--write", writes, "topic to write (repeatable)");
  app.add_option("--duration", duration, "seconds to stay up");
  app.add_flag("--ignore-term", ignoreTerm, "ignore SIGTERM (to test SIGKILL escalation)");
  CLI11_PARSE(app, argc, argv);

  dds::ShutdownSignal shutdown;
  if (ignoreTerm) std::signal(SIGTERM, SIG_IGN);
  dds::Participant p(dds::namedOptions(name, partitions));
  using ObsType = visform::msg::ObservationsPubSubType;
  std::vector<dds::Reader<ObsType>> readers;
  std::vector<dds::Writer<ObsType>> writers;
  for (const auto& t : reads) readers.push_back(p.makeReader<ObsType>(t, dds::qos::observations()));
  for (const auto& t : writes) writers.push_back(p.makeWriter<ObsType>(t, dds::qos::observations()));
  std::cout << "probe " << name << " up on domain " << p.domain() << std::endl;
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<int>(duration * 1000));
  std::uint64_t seq = 0;
  while (!shutdown.waitFor(std::chrono::milliseconds(100)) && std::chrono::steady_clock::now() < end) {
    visform::msg::Observations m;
    m.frame_seq(seq++);
    for (auto& w : writers) w.write(m);
    for (auto& r : readers) r.takeAll();
  }
  std::cout << "probe " << name << " down" << std::endl;
  return 0;
}

}  // namespace visform

int main(int argc, char** argv) { return visform::runProbe(argc, argv); }
