#include "scenario_setup.hpp"

#include <algorithm>
#include <cmath>

namespace visform::world {

WorldSetup setupFromScenario(const scenario::Scenario& sc) {
  WorldSetup s;
  s.physics.dt = 1.0 / sc.world.physics_rate;
  s.control_dt = sc.time.dt;
  s.pan = sc.camera.pan;
  s.pan_rate = sc.camera.pan_rate;
  s.odom_noise = sc.world.odom_noise;
  s.seed = sc.seed;
  for (const auto& r : sc.robots) {
    RobotSetup rs;
    rs.id = r.id;
    rs.pose = r.pose;
    rs.v0 = r.speed;
    rs.body.length = r.body.length;
    rs.body.width = r.body.width;
    rs.body.height = r.body.height;
    rs.body.limits = r.limits;
    rs.body.k_v = 1.0 / sc.time.dt;  // the laws' v = v_own + F dt then means force F
    rs.body.k_w = 1.0 / sc.time.dt;
    rs.camera_d = r.limits.d;
    s.robots.push_back(rs);
  }
  return s;
}

ProtocolConfig protocolFromScenario(const scenario::Scenario& sc, bool lockstep) {
  ProtocolConfig p;
  p.lockstep = lockstep;
  p.dt_ns = std::llround(sc.time.dt * 1e9);
  p.ticks_per_frame = scenario::ticksPerFrame(sc);
  p.latency_ns = lockstep ? scenario::latencyTicks(sc) * p.dt_ns : 0;
  p.image_width = sc.camera.width;
  p.image_height = sc.camera.height;
  p.command_timeout_s = sc.world.command_timeout;
  return p;
}

}  // namespace visform::world
