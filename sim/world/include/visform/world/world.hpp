#pragma once
// The simulated world of one experiment, without DDS or clocks: the robots'
// bodies (Physics at 1 kHz), their camera pan joints, noisy wheel odometry and
// the run's events (collisions, robots declared dead). The world process
// (main.cpp) drives it one control tick at a time; so do the unit tests.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "visform/core/rng.hpp"
#include "visform/core/se2.hpp"
#include "visform/world/pan_joint.hpp"
#include "visform/world/physics.hpp"

namespace visform::world {

struct RobotSetup {
  int id = 0;
  core::Pose2 pose;
  double v0 = 0.0;  // initial forward speed [m/s]
  BodyConfig body;
  double camera_d = 0.0;  // camera ahead of the axle [m] (§2.1)
};

struct WorldSetup {
  std::vector<RobotSetup> robots;
  PhysicsConfig physics;
  double control_dt = 0.01;  // one tick [s]; a whole number of physics steps
  double pan_rate = 3.0;     // [rad/s]
  bool pan = true;           // false: pan joints stay at 0
  Eigen::Vector2d odom_noise = Eigen::Vector2d::Zero();  // std dev of (v, w)
  std::uint64_t seed = 1;
};

struct RobotTruth {
  int id = 0;
  core::Pose2 pose;
  double v = 0.0, w = 0.0;
  double pan = 0.0, pan_command = 0.0;
  bool alive = true;
};

struct Odometry {
  double v = 0.0, w = 0.0;
};

struct Event {
  double t = 0.0;
  std::string kind;         // "collision", "collision_end", "dead"
  std::vector<int> robots;  // robot ids involved
  std::string detail;
};

class World {
 public:
  explicit World(const WorldSetup& setup);

  // Command of robot `id` for the next ticks (ignored once it is dead).
  void setCommand(int id, double v, double w);
  void setPanCommand(int id, double angle);
  // Declares a robot dead: it brakes to a stop and its commands are ignored.
  void kill(int id, const std::string& why);
  // A dead robot that speaks again (its controller was restarted) is alive again.
  void revive(int id, const std::string& why);
  // One control tick: physics steps, pan joints, collision events.
  // `before_substep(s)` runs before each of the tick's physics steps
  // (s = 0 … substeps() − 1): the realtime world paces them in wall time and
  // takes commands in between, so a command acts within a physics step of
  // its arrival rather than at the next tick.
  void advance(const std::function<void(int)>& before_substep = {});
  int substeps() const { return steps_per_tick_; }

  std::int64_t tick() const { return tick_; }
  double time() const;  // tick × control_dt [s]
  const std::vector<int>& ids() const { return ids_; }
  std::vector<RobotTruth> truth() const;
  RobotTruth truth(int id) const;
  bool alive(int id) const;
  double cameraOffset(int id) const;
  // Noisy wheel odometry of robot id now (draws from that robot's own stream).
  Odometry odometry(int id);
  // Events since the last call, in time order.
  std::vector<Event> takeEvents();

 private:
  int index(int id) const;

  WorldSetup setup_;
  Physics physics_;
  std::vector<int> ids_;
  std::map<int, int> index_;  // robot id -> physics index
  std::vector<PanJoint> pans_;
  std::vector<bool> alive_;
  std::vector<core::Rng> odom_rng_;
  std::set<std::pair<int, int>> touching_;  // robot id pairs in contact
  std::vector<Event> events_;
  int steps_per_tick_ = 10;
  std::int64_t tick_ = 0;
};

}  // namespace visform::world
