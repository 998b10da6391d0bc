#include "visform/world/world.hpp"

#include <cmath>
#include <sstream>

#include "visform/core/error.hpp"

namespace visform::world {

World::World(const WorldSetup& setup) : setup_(setup), physics_(setup.physics) {
  const double ratio = setup.control_dt / setup.physics.dt;
  steps_per_tick_ = static_cast<int>(std::lround(ratio));
  if (steps_per_tick_ < 1 || std::abs(ratio - steps_per_tick_) > 1e-6)
    throw core::InputError("world: control period must be a whole number of physics steps");
  core::Rng root(setup.seed);
  for (const auto& r : setup.robots) {
    if (index_.count(r.id))
      throw core::InputError("world: robot " + std::to_string(r.id) + " twice");
    const int k = physics_.addRobot(r.body, r.pose, r.v0);
    index_[r.id] = k;
    ids_.push_back(r.id);
    PanJoint pan;
    pan.rate = setup.pan_rate;
    pans_.push_back(pan);
    alive_.push_back(true);
    odom_rng_.push_back(root.fork(0x0D0000 + static_cast<std::uint64_t>(r.id)));
  }
}

int World::index(int id) const {
  auto it = index_.find(id);
  if (it == index_.end()) throw core::InputError("world: no robot " + std::to_string(id));
  return it->second;
}

void World::setCommand(int id, double v, double w) {
  const int k = index(id);
  if (alive_[k]) physics_.setCommand(k, v, w);
}

void World::setPanCommand(int id, double angle) {
  const int k = index(id);
  if (setup_.pan && alive_[k]) pans_[k].setCommand(angle);
}

void World::kill(int id, const std::string& why) {
  const int k = index(id);
  if (!alive_[k]) return;
  alive_[k] = false;
  physics_.setCommand(k, 0.0, 0.0);
  events_.push_back({time(), "dead", {id}, why});
}

void World::revive(int id, const std::string& why) {
  const int k = index(id);
  if (alive_[k]) return;
  alive_[k] = true;
  events_.push_back({time(), "revived", {id}, why});
}

void World::advance(const std::function<void(int)>& before_substep) {
  for (int s = 0; s < steps_per_tick_; ++s) {
    if (before_substep) before_substep(s);
    physics_.step();
  }
  for (auto& p : pans_) p.step(setup_.control_dt);
  ++tick_;
  std::set<std::pair<int, int>> now;
  for (const auto& c : physics_.contacts()) {
    const std::pair<int, int> pair{ids_[c.a], ids_[c.b]};
    now.insert(pair);
    if (!touching_.count(pair)) {
      std::ostringstream detail;
      detail << "depth " << c.depth << " m at (" << c.x << ", " << c.y << ")";
      events_.push_back({time(), "collision", {pair.first, pair.second}, detail.str()});
    }
  }
  for (const auto& pair : touching_)
    if (!now.count(pair))
      events_.push_back({time(), "collision_end", {pair.first, pair.second}, ""});
  touching_ = std::move(now);
}

double World::time() const { return static_cast<double>(tick_) * setup_.control_dt; }

RobotTruth World::truth(int id) const {
  const int k = index(id);
  const BodyState s = physics_.state(k);
  return {id, s.pose, s.v, s.w, pans_[k].angle, pans_[k].command, static_cast<bool>(alive_[k])};
}

std::vector<RobotTruth> World::truth() const {
  std::vector<RobotTruth> out;
  for (int id : ids_) out.push_back(truth(id));
  return out;
}

bool World::alive(int id) const { return alive_[index(id)]; }

double World::cameraOffset(int id) const { return setup_.robots[index(id)].camera_d; }

Odometry World::odometry(int id) {
  const int k = index(id);
  const BodyState s = physics_.state(k);
  auto& rng = odom_rng_[k];
  Odometry o{s.v, s.w};
  if (setup_.odom_noise.x() > 0) o.v += rng.normal(0.0, setup_.odom_noise.x());
  if (setup_.odom_noise.y() > 0) o.w += rng.normal(0.0, setup_.odom_noise.y());
  return o;
}

std::vector<Event> World::takeEvents() { return std::exchange(events_, {}); }

}  // namespace visform::world
