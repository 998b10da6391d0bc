// visform-room-probe: camera frames of every size around one RTPS fragment,
// from a secure writer to a secure reader (security_room_test.py). Frames a
// little longer than a fragment end in a short last fragment, which Fast DDS
// 2.9.1 packs behind the full one; without the room for the RTPS protection
// (libs/dds/src/rtps_room.cpp) some of those sizes abort the writer.
//
//   visform-room-probe --role reader --name robot2/vision --security keys/robot2/vision
//   visform-room-probe --role writer --name world --security keys/world --from 64000 --to 66000
//
// Prints one JSON line: written (writer) or received (reader) frames, and
// whether the room is bound.
#include <sensor_msgs/msg/ImagePubSubTypes.h>

#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "visform/cli/program.hpp"
#include "visform/dds/participant.hpp"
#include "visform/dds/rtps_room.hpp"
#include "visform/dds/topics.hpp"

namespace {

using namespace std::chrono_literals;
using ImageType = sensor_msgs::msg::dds_::Image_PubSubType;

struct Options {
  std::string role;
  std::string name;
  std::string security;
  int robot = 2;
  int from = 64000;
  int to = 66000;
  int step = 4;
  double period_ms = 2.0;
  double timeout_s = 60.0;
};

visform::dds::Participant participant(const Options& o) {
  auto opt = visform::dds::namedOptions(o.name, {visform::dds::topics::robotPartition(o.robot)});
  opt.security_dir = o.security;
  return visform::dds::Participant(opt);
}

int writer(const Options& o) {
  auto p = participant(o);
  auto w = p.makeWriter<ImageType>(visform::dds::topics::image(o.robot), visform::dds::qos::image(false));
  nlohmann::json out{{"role", "writer"}, {"room", visform::dds::rtpsRoomActive()}};
  if (!w.waitForReaders(1, std::chrono::milliseconds(static_cast<long>(o.timeout_s * 1e3)))) {
    out["error"] = "no reader matched";
    std::cout << out.dump() << std::endl;
    return visform::cli::kExitFailure;
  }
  std::this_thread::sleep_for(1s);  // matched here is not yet matched there
  int written = 0;
  sensor_msgs::msg::dds_::Image_ frame;
  frame.encoding("mono8");
  frame.height(1);
  for (int n = o.from; n <= o.to; n += o.step) {
    frame.width(static_cast<std::uint32_t>(n));
    frame.step(static_cast<std::uint32_t>(n));
    frame.data().assign(static_cast<std::size_t>(n), static_cast<std::uint8_t>(n & 0xff));
    if (w.write(frame)) ++written;
    std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(o.period_ms));
  }
  std::this_thread::sleep_for(1s);  // let the last frames leave before the reader is told
  out["written"] = written;
  std::cout << out.dump() << std::endl;
  return visform::cli::kExitOk;
}

int reader(const Options& o) {
  auto p = participant(o);
  auto r = p.makeReader<ImageType>(visform::dds::topics::image(o.robot), visform::dds::qos::image(false));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<long>(o.timeout_s * 1e3));
  int received = 0;
  std::size_t smallest = 0, largest = 0;
  auto last = std::chrono::steady_clock::time_point{};
  while (std::chrono::steady_clock::now() < deadline) {
    // Done once frames came and then stopped for 3 s (the writer ended or died).
    if (received > 0 && std::chrono::steady_clock::now() - last > 3s) break;
    if (auto f = r.waitForSample(100ms)) {
      ++received;
      last = std::chrono::steady_clock::now();
      smallest = smallest == 0 ? f->data().size() : std::min(smallest, f->data().size());
      largest = std::max(largest, f->data().size());
    }
  }
  std::cout << nlohmann::json{{"role", "reader"},   {"received", received},
                              {"smallest", smallest}, {"largest", largest},
                              {"room", visform::dds::rtpsRoomActive()}}
                   .dump()
            << std::endl;
  return visform::cli::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  visform::cli::Program program("visform-room-probe",
                                "camera frames of every size around one RTPS fragment, secure writer to secure reader");
  Options o;
  auto& app = program.app();
  app.add_option("--role", o.role, "writer or reader")->required()->check(CLI::IsMember({"writer", "reader"}));
  app.add_option("--name", o.name, "participant name (its identity in the keys folder)")->required();
  app.add_option("--security", o.security, "this participant's DDS Security folder")->required();
  app.add_option("--robot", o.robot, "robot whose camera topic is used")->check(visform::cli::positive());
  app.add_option("--from", o.from, "smallest frame, bytes")->check(visform::cli::inRange(1, 1e6));
  app.add_option("--to", o.to, "largest frame, bytes")->check(visform::cli::inRange(1, 1e6));
  app.add_option("--step", o.step, "bytes between frame sizes")->check(visform::cli::inRange(1, 1e6));
  app.add_option("--period-ms", o.period_ms, "pause between frames, ms")->check(visform::cli::nonNegative());
  app.add_option("--timeout", o.timeout_s, "seconds to wait for the peer")->check(visform::cli::positive());
  return program.run(argc, argv, [&] { return o.role == "writer" ? writer(o) : reader(o); });
}
