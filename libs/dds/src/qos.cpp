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

Qos image(bool lockstep) {
  // Lockstep: the world waits for every robot's answer before the next frame,
  // so a reliable depth of 2 never drops one; realtime: only the newest matters.
  return lockstep ? make(kReliable, 2) : make(Qos::Reliability::BestEffort, 1);
}

Qos cameraInfo() {
  Qos q = make(kReliable, 1);
  q.durability = Qos::Durability::TransientLocal;  // late joiners get it
  return q;
}

Qos pan() { return make(kReliable, 5); }
Qos odom() { return make(kReliable, 10); }
Qos observations() { return make(kReliable, 10); }
Qos cmdVel() { return make(kReliable, 1); }

Qos status() {
  Qos q = make(kReliable, 1);
  q.livelinessLease = std::chrono::milliseconds(1000);  // DESIGN §2
  return q;
}

Qos groundTruth() { return make(kReliable, 100); }

}  // namespace visform::dds::qos
