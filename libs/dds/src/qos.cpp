#include "visform/dds/qos.hpp"

namespace visform::dds::qos {
namespace {

Qos make(Qos::Reliability r, int depth) {
  Qos q;
  q.reliability = r;
  q.depth = depth;
  return q;
}

constexpr auto kReliable = Qos::Reliability::Reliable;

}  // namespace

Qos clock() { return make(kReliable, 1); }

Qos image(bool lockstep, bool lossy) {
  // Lockstep: the world waits for every robot's answer before the next frame,
  // so a reliable depth of 2 never drops one; realtime: only the newest matters.
  // A lost fragment of a frame (over UDP: 5 datagrams of 44 IP packets
  // each) waits for the next heartbeat: with the default 3 s, longer than
  // the world's command timeout, so the robot was declared dead.
  if (lossy) {
    // Over lossy links a best-effort frame is lost when any of its packets
    // is (2 % loss: 98 % of whole frames). Reliable keep-last 1 repairs the
    // lost fragments within a few ms and still never queues an old frame:
    // the next write replaces one not yet repaired. The heartbeat: a frame
    // whose last fragment (and its piggybacked heartbeat) was lost is asked
    // for this long after, well within a camera period.
    Qos q = make(kReliable, lockstep ? 2 : 1);
    q.heartbeat_period = std::chrono::milliseconds(10);
    q.prompt_repair = true;
    return q;
  }
  if (!lockstep) return make(Qos::Reliability::BestEffort, 1);
  Qos q = make(kReliable, 2);
  q.heartbeat_period = std::chrono::milliseconds(100);
  return q;
}

Qos cameraInfo() {
  Qos q = make(kReliable, 1);
  q.durability = Qos::Durability::TransientLocal;  // late joiners get it
  return q;
}

// Lockstep waits for both directions of pan (the world's pan state of a
// frame, the vision service's pan command for it): the image's short
// heartbeat for them too.
Qos pan(bool lossy) {
  Qos q = make(kReliable, 5);
  q.heartbeat_period = std::chrono::milliseconds(lossy ? 20 : 100);
  q.prompt_repair = lossy;  // a realtime window waits for its pan state
  return q;
}
// Odometry and cmd_vel, one each per robot and control tick: best effort.
// Reliable, each sample would carry a heartbeat (a KEEP_LAST history is
// always full, and Fast DDS then piggybacks one on every DATA) that the
// reader answers with an ACKNACK from its event thread: two more messages
// and about three more thread wakes per sample, the most frequent samples
// of the swarm. Lockstep stays lossless: the world sends a tick's odometry
// again while its command is missing, and the controller answers a repeated
// tick with the same command (docs/architecture.md §3).
Qos odom() { return make(Qos::Reliability::BestEffort, 10); }
Qos observations() {  // the controller waits for them every camera tick
  Qos q = make(kReliable, 10);
  q.heartbeat_period = std::chrono::milliseconds(100);
  // A restarted controller's reader can match the (surviving) vision
  // service's writer before that writer has matched it: the frame answered
  // meanwhile would be lost to it, and its tick decided by a timeout. With
  // the writer's history it comes on the match (older ones are dropped by
  // stamp).
  q.durability = Qos::Durability::TransientLocal;
  return q;
}
Qos cmdVel() { return make(Qos::Reliability::BestEffort, 1); }

Qos status() {
  Qos q = make(kReliable, 1);
  q.liveliness_lease = std::chrono::milliseconds(1000);  // docs/architecture.md §2
  return q;
}

Qos groundTruth() { return make(kReliable, 100); }

}  // namespace visform::dds::qos
