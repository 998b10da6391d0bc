// Endpoint QoS presets of docs/architecture.md §2. A small value type so callers never need
// the Fast DDS QoS classes; the writer and reader of a topic use the same preset.
#pragma once

#include <chrono>

namespace visform::dds {

struct Qos {
  enum class Reliability { BestEffort, Reliable };
  enum class Durability { Volatile, TransientLocal };

  Reliability reliability = Reliability::Reliable;
  Durability durability = Durability::Volatile;
  int depth = 10;  // KEEP_LAST depth
  // Liveliness lease; zero means infinite. Manual by topic: each write
  // asserts the writer, so a reader notices after this long a writer that
  // stopped writing, because its process died or its loop stalled
  // (docs/architecture.md §2, status topic: services write it every 0.5 s).
  std::chrono::milliseconds liveliness_lease{0};
  // Reliable writers: the period of their heartbeats; zero means Fast DDS's
  // default (3 s). A lost fragment is repaired only after the reader hears
  // one, so a writer whose sample the reader waits for sets it short.
  std::chrono::milliseconds heartbeat_period{0};
  // Reliable over links that lose packets (lossyLinksFromEnv): the reader
  // answers a heartbeat after 5 ms instead of 50, the writer repairs at once
  // (no 200 ms NACK suppression). Costs event-thread wakes per sample, so
  // only where packets are lost (libs/dds/README.md, "Lossy links").
  bool prompt_repair = false;
};

namespace qos {

Qos clock();               // reliable, keep-last 1
// lossy (lossyLinksFromEnv): frames and pan go reliable with prompt repair,
// realtime frames too (reliable keep-last 1): a 640x480 frame is ~210 UDP
// packets, so best effort loses nearly every frame at 2 % packet loss.
Qos image(bool lockstep, bool lossy = false);  // best-effort keep-last 1 (realtime) / reliable keep-last 2 (lockstep)
Qos cameraInfo();          // reliable, transient-local, keep-last 1
Qos pan(bool lossy = false);  // reliable, keep-last 5
Qos odom();                // best-effort, keep-last 10 (lockstep: the world resends)
Qos observations();        // reliable, keep-last 10, transient local
Qos cmdVel();              // best-effort, keep-last 1 (lockstep: answers resent odometry)
Qos status();              // reliable, keep-last 1, liveliness lease 1 s
Qos groundTruth();         // reliable, keep-last 100

// Start-up: a follower's controller waits up to this long for its vision
// service's observations writer before it creates its cmd_vel writer (so
// the first frame's observations are not missed, and the world's start-up
// check, which waits for cmd_vel, covers that discovery); and the world
// allows this much more than its command timeout for the first tick's
// answers. One constant, two processes.
// A restarted service's first answers get the same grace (the world holds
// the tick for it: sim/world WorldCore::rejoin).
inline constexpr std::chrono::seconds kFirstAnswerWait{10};

// Lockstep: the longest the world waits for one tick's answer of a robot,
// its command timeout plus kFirstAnswerWait (the first tick, a restarted
// service) [wall s]. A service waiting for an input of the tick (the
// controller for its frame's observations, the vision service for its
// frame's pan state) waits at least this long before it goes on without:
// whenever the world got the robot's answer in time, the answer used that
// input, whatever the load. (It stops waiting sooner when the world went
// on: a later tick's input came.)
inline double lockstepAnswerBound(double command_timeout_s) {
  return command_timeout_s + static_cast<double>(kFirstAnswerWait.count()) + 1.0;
}

}  // namespace qos
}  // namespace visform::dds
