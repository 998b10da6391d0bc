#include "visform/world/world_core.hpp"

#include <algorithm>
#include <cstdio>
#include <iterator>

#include "visform/core/error.hpp"

namespace visform::world {

namespace {

std::string fixed(double x, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}

std::string seconds(std::int64_t ns) { return fixed(static_cast<double>(ns) * 1e-9, 3); }

WorldCore::WallClock::duration wallSeconds(double s) {
  return std::chrono::duration_cast<WorldCore::WallClock::duration>(
      std::chrono::duration<double>(s));
}

}  // namespace

WorldCore::WorldCore(const WorldSetup& setup, ProtocolConfig config, std::vector<int> cameras)
    : world_(setup), config_(config) {
  if (config_.ticks_per_frame < 1) throw core::InputError("world: ticks_per_frame must be >= 1");
  for (int id : cameras)
    if (std::find(world_.ids().begin(), world_.ids().end(), id) == world_.ids().end())
      throw core::InputError("world: camera of robot " + std::to_string(id) +
                             ", which is not a robot of the world");
  for (int id : world_.ids()) {
    Robot r;
    r.id = id;
    r.camera = std::find(cameras.begin(), cameras.end(), id) != cameras.end();
    robots_.push_back(std::move(r));
  }
}

WorldCore::Robot& WorldCore::robot(int id) {
  for (auto& r : robots_)
    if (r.id == id) return r;
  throw core::InputError("world: no robot " + std::to_string(id));
}

const WorldCore::Robot& WorldCore::robot(int id) const {
  return const_cast<WorldCore*>(this)->robot(id);
}

bool WorldCore::hasCamera(int id) const { return robot(id).camera; }

void WorldCore::start(WallTime now) {
  for (auto& r : robots_) r.last_command = now;
}

std::vector<CameraShot> WorldCore::cameraTick(std::int64_t stamp_ns) {
  std::vector<CameraShot> shots;
  for (auto& r : robots_) {
    if (!r.camera) continue;
    const bool live = config_.lockstep && world_.alive(r.id);
    // Realtime: a vision service that answered a frame within answer_grace
    // is there; a frame of its it did not answer was lost on the way (a lossy
    // link) or came too late: after two camera periods the next goes anyway,
    // in the window it asked for last. (Waiting for the probe instead, and
    // then whole frames, turned every lost frame into a second of blindness.)
    const bool listening = !config_.lockstep && r.frame_answered_ns >= 0 &&
                           stamp_ns - r.frame_answered_ns <= config_.answer_grace_ns;
    if (!live && !listening && r.lastFrameUnanswered()) r.window = {};
    // Lockstep, dead: probes only, answered or not (a frame per answer would
    // make what its vision saw depend on how fast it answered).
    const bool answered_last = !config_.lockstep && r.frame_answered_ns >= r.frame_sent_ns;
    const bool lost = listening && stamp_ns - r.frame_sent_ns >=
                                       2 * std::int64_t{config_.ticks_per_frame} * config_.dt_ns;
    const bool due = live || r.frame_sent_ns < 0 || answered_last || lost ||
                     stamp_ns - r.frame_sent_ns >= config_.probe_ns;
    if (config_.lockstep && !live && due) r.frame_probe_ns = stamp_ns;
    shots.push_back({r.id, r.window, due});
  }
  return shots;
}

bool WorldCore::odometryDue(int id, std::int64_t stamp_ns) {
  Robot& r = robot(id);
  if (!config_.lockstep || world_.alive(id)) {
    r.odom_probe_ns = -1;
    return true;
  }
  // A camera robot's odometry probe goes with its camera's probe frame: it
  // is revived by a cmd_vel and a pan command of about one tick, and its
  // controller answers a camera tick after that frame's observations. Probes
  // of their own (1 s from its death on, the frames' 1 s from its last frame,
  // on camera ticks) never met: a robot declared dead for a stall of its
  // services stayed dead while both answered (robots 4 and 7 of a vision
  // chaos run on a loaded machine, until a restart of one of them).
  if (r.camera) return r.frame_probe_ns == stamp_ns;
  if (r.odom_probe_ns >= 0 && stamp_ns - r.odom_probe_ns < config_.probe_ns) return false;
  r.odom_probe_ns = stamp_ns;
  return true;
}

void WorldCore::framesSent(std::int64_t stamp_ns, const std::vector<CameraShot>& shots) {
  for (const CameraShot& s : shots) {
    if (!s.draw) continue;
    Robot& r = robot(s.id);
    r.frame_sent_ns = stamp_ns;
    ++(s.window.whole() ? counts_.frames_whole : counts_.frames_windowed);
    if (config_.lockstep && world_.alive(r.id)) r.pans_due.push_back(stamp_ns);
  }
}

void WorldCore::expect(int id, std::int64_t stamp_ns, WallTime now, bool first_tick) {
  Robot& r = robot(id);
  r.tick_ns = stamp_ns;
  if (r.wait) {  // what the last tick's answer says of a restarted service
    if (r.wait->got_cmd) r.rejoin_controller = false;
    if (r.wait->pan_due && !r.wait->pan_frame) r.rejoin_vision = false;
  }
  r.wait.reset();
  if (!world_.alive(id)) return;
  Wait w;
  w.stamp_ns = stamp_ns;
  w.timeout_s = config_.command_timeout_s;
  w.deadline = now + wallSeconds(config_.command_timeout_s);
  if (r.rejoin_vision || r.rejoin_controller) {
    w.deadline += wallSeconds(config_.rejoin_grace_s);
    w.timeout_s += config_.rejoin_grace_s;
  }
  if (first_tick) {
    // One grace for every robot together: robots waited for in turn do not
    // each add it, and each still gets a whole command timeout of its own.
    if (!first_deadline_)
      first_deadline_ = now + wallSeconds(config_.command_timeout_s + config_.first_tick_grace_s);
    w.deadline = std::max(w.deadline, *first_deadline_);
    w.timeout_s = std::chrono::duration<double>(w.deadline - now).count();
  }
  w.next_resend = now + config_.resend_period;
  if (!r.pans_due.empty() && r.pans_due.front() + config_.latency_ns <= stamp_ns)
    w.pan_frame = r.pans_due.front();
  w.pan_due = w.pan_frame.has_value();
  r.wait = w;
  takeDuePan(r);  // its answer may have come while the world waited for others
}

bool WorldCore::answered(int id) const {
  const Robot& r = robot(id);
  return r.wait && r.wait->got_cmd && !r.wait->pan_frame;
}

bool WorldCore::waiting(int id) const {
  const Robot& r = robot(id);
  return r.wait && !answered(id);
}

bool WorldCore::hasCommand(int id) const {
  const Robot& r = robot(id);
  return r.wait && r.wait->got_cmd;
}

WorldCore::WallTime WorldCore::deadline(int id) const {
  const Robot& r = robot(id);
  return r.wait ? r.wait->deadline : WallTime::max();
}

bool WorldCore::recent(const Robot& r, std::int64_t stamp_ns) const {
  const std::int64_t window =
      std::max<std::int64_t>(config_.revive_ticks, 2 * config_.ticks_per_frame) * config_.dt_ns;
  return stamp_ns + window >= r.tick_ns && stamp_ns <= r.tick_ns;
}

bool WorldCore::aliveAnswer(const Robot& r, std::int64_t stamp_ns) const {
  // The world does not wait for a dead robot: its answer to the newest probe
  // may come more than revive_ticks later (a whole frame drawn and searched,
  // a controller resumed from a pause working through its backlog, while
  // the others' ticks go on).
  const std::int64_t probe = r.camera ? r.frame_probe_ns : r.odom_probe_ns;
  return recent(r, stamp_ns) || (probe >= 0 && stamp_ns == probe);
}

void WorldCore::takeDuePan(Robot& r) {
  if (!r.wait || !r.wait->pan_frame) return;
  const auto it = r.pan_answers.find(*r.wait->pan_frame);
  if (it == r.pan_answers.end()) return;
  world_.setPanCommand(r.id, it->second.angle);
  r.window = clipWindow(it->second.window, config_.image_width, config_.image_height);
  r.pan_answers.erase(r.pan_answers.begin(), std::next(it));
  r.pans_due.pop_front();
  r.wait->pan_frame.reset();
}

void WorldCore::onPanCommand(int id, const PanCommand& m) {
  Robot& r = robot(id);
  r.frame_answered_ns = std::max(r.frame_answered_ns, m.frame_ns);
  if (!world_.alive(id)) {
    if (config_.lockstep && aliveAnswer(r, m.frame_ns)) r.last_pan_answer_ns = m.frame_ns;
    return;
  }
  if (!config_.lockstep) {
    world_.setPanCommand(id, m.angle);
    r.window = clipWindow(m.window, config_.image_width, config_.image_height);
    return;
  }
  if (!r.pans_due.empty() && m.frame_ns >= r.pans_due.front()) r.pan_answers[m.frame_ns] = m;
  takeDuePan(r);
}

void WorldCore::apply(Robot& r, const VelocityCommand& c, WallTime now) {
  world_.setCommand(r.id, c.v, c.w);
  r.last_command = now;
  r.held_stop = false;
}

bool WorldCore::onCommand(int id, const VelocityCommand& c, WallTime now) {
  Robot& r = robot(id);
  if (!world_.alive(id)) {
    if (!config_.lockstep) {
      world_.revive(id, "cmd_vel again (realtime)");
    } else {
      const bool vision_back =
          !r.camera || (r.last_pan_answer_ns >= 0 && aliveAnswer(r, r.last_pan_answer_ns));
      if (!aliveAnswer(r, c.stamp_ns) || !vision_back) return false;
      world_.revive(id, "cmd_vel for t=" + seconds(c.stamp_ns) + " s" +
                            (r.camera ? " and its vision answers again" : ""));
    }
    apply(r, c, now);
    return true;
  }
  if (config_.lockstep) {
    if (!r.wait || c.stamp_ns != r.wait->stamp_ns) return false;
    r.wait->got_cmd = true;
  }
  apply(r, c, now);
  return true;
}

void WorldCore::rejoin(int id, const std::string& service, const std::string& why) {
  Robot& r = robot(id);
  if (service != "vision" && service != "controller")
    throw core::InputError("world: rejoin of robot" + std::to_string(id) + "'s '" + service +
                           "': not a service (vision, controller)");
  if (!world_.alive(id)) {
    world_.revive(id, why);
    r.pans_due.clear();
    r.pan_answers.clear();
    r.window = {};
  }
  (service == "vision" ? r.rejoin_vision : r.rejoin_controller) = true;
}

std::vector<std::string> WorldCore::rejoining(int id) const {
  const Robot& r = robot(id);
  std::vector<std::string> out;
  if (r.rejoin_vision) out.emplace_back("vision");
  if (r.rejoin_controller) out.emplace_back("controller");
  return out;
}

void WorldCore::declareDead(Robot& r, const std::string& why) {
  world_.kill(r.id, why);
  // A restart that did not answer within its grace is over: the next one
  // (or an answer that revives the robot) starts afresh.
  r.rejoin_vision = r.rejoin_controller = false;
  // A revived robot starts afresh: no frames in flight, a whole frame first.
  r.pans_due.clear();
  r.pan_answers.clear();
  r.window = {};
  r.wait.reset();
  r.frame_probe_ns = -1;
}

WorldCore::Poll WorldCore::poll(int id, WallTime now) {
  Robot& r = robot(id);
  if (!world_.alive(id)) return Poll::Wait;
  if (!config_.lockstep) {
    if (now - r.last_command > wallSeconds(config_.command_timeout_s)) {
      world_.kill(id, "no cmd_vel for " + fixed(config_.command_timeout_s, 1) + " s (realtime)");
      return Poll::Dead;
    }
    // A command no newer one followed for command_hold is not held: the
    // robot stops, as a motor controller's watchdog stops it (a robot cut off
    // by a 4 s partition drove its last command blind until it was declared
    // dead, 2 s at full speed, and lost its leader for good).
    if (!r.held_stop && now - r.last_command > wallSeconds(config_.command_hold_s)) {
      world_.setCommand(id, 0.0, 0.0);
      r.held_stop = true;
    }
    return Poll::Wait;
  }
  if (!r.wait || answered(id)) return Poll::Wait;
  Wait& w = *r.wait;
  if (now >= w.deadline) {
    // A missing pan command first: the controller holds the tick for the
    // frame's observations, so a silent vision leaves both missing.
    const std::string why =
        w.pan_frame ? "no pan command for the frame of t=" + seconds(*w.pan_frame) + " s" +
                          (w.got_cmd ? "" : " (nor cmd_vel)")
                    : "no cmd_vel for t=" + seconds(w.stamp_ns) + " s";
    std::string restarted;
    for (const auto& service : rejoining(id))
      restarted += (restarted.empty() ? "" : " and ") + service;
    declareDead(r, why + " within " + fixed(w.timeout_s, 1) + " s" +
                       (restarted.empty() ? "" : " (the restarted " + restarted + " never answered)"));
    return Poll::Dead;
  }
  if (!w.got_cmd && now >= w.next_resend) {
    w.next_resend = now + config_.resend_period;
    ++counts_.odom_resends;
    return Poll::ResendOdometry;
  }
  return Poll::Wait;
}

}  // namespace visform::world
