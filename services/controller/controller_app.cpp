#include "controller_app.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <stdexcept>

namespace visform::controller_service {

namespace {

// The controller's readers receive over UDP (dds::TransportOptions::
// receive_over_udp). Best-effort odometry to a reader with shared-memory and
// UDP locators goes over both (Fast DDS 2.9's stateless writers send to
// every locator: each sample a sendto and an SHM push, taken twice by two
// listener threads), and a vision service killed inside the controller's
// SHM port lock cannot stall its odometry.
dds::ParticipantOptions controllerParticipant(int robot) {
  dds::ParticipantOptions o = dds::robotOptions(robot, "controller");
  o.transport.receive_over_udp = true;
  o.transport.receive_thread_per_reader = true;  // ControllerApp::run says why
  return o;
}

}  // namespace

ControllerApp::ControllerApp(const scenario::Scenario& sc, ControllerOptions options,
                             dds::ShutdownSignal& shutdown)
    : opt_(options),
      shutdown_(shutdown),
      core_(sc, options.robot),
      dt_ns_(std::llround(sc.time.dt * 1e9)),
      ticks_per_frame_(scenario::ticksPerFrame(sc)),
      latency_ns_(options.lockstep ? scenario::latencyTicks(sc) * dt_ns_ : 0),
      participant_(controllerParticipant(options.robot)),
      odom_(participant_.makeReader<nav_msgs::msg::dds_::Odometry_PubSubType>(
          dds::topics::odom(options.robot), dds::qos::odom())),
      observations_(participant_.makeReader<visform::msg::ObservationsPubSubType>(
          dds::topics::observations(options.robot), dds::qos::observations())),
      status_(participant_, options.robot, "controller"),
      observation_wait_s_(options.observation_timeout.value_or(
          dds::qos::lockstepAnswerBound(sc.world.command_timeout))) {
  core_.setDelayedActuation(opt_.delayed_actuation);
  if (!opt_.trace_path.empty()) {
    trace_.open(opt_.trace_path);
    if (!trace_) throw std::runtime_error("cannot write " + opt_.trace_path);
    trace_ << "cmd_stamp_ns,frame_stamp_ns\n";
  }
  if (!opt_.safety_log_path.empty()) {
    // Appended to: a controller started again (a fault) keeps its predecessor's lines.
    safety_log_.open(opt_.safety_log_path, std::ios::app);
    if (!safety_log_) throw std::runtime_error("cannot write " + opt_.safety_log_path);
    if (safety_log_.tellp() == 0) safety_log_ << "t,event,closest,distance\n" << std::flush;
  }
}

std::optional<std::vector<Seen>> ControllerApp::frameFor(std::int64_t stamp_ns) {
  // The frame to wait for. Lockstep: this camera tick's (it carries this
  // tick's stamp; vision answers every frame, even with nothing seen).
  // Realtime: the newest camera tick's, on that tick and the ones after it
  // until its observations have come (with 7 robots a frame can be drawn after
  // the next tick has begun: it is used as soon as it is seen), and only while
  // vision answers at all (a dead vision service must not delay every
  // command). Then use the frame of this tick (lockstep) or the newest one.
  for (auto& m : observations_.takeAll()) pending_.push_back(std::move(m));
  used_frame_ns_.reset();
  std::optional<std::int64_t> expect;  // stamp of the frame to wait for
  const std::int64_t frame_ns = ticks_per_frame_ * dt_ns_;
  // Lockstep: this tick uses the frame taken camera.latency earlier, if that
  // tick was a camera tick.
  const std::int64_t due_ns = stamp_ns - latency_ns_;
  const bool camera_tick = due_ns >= 0 && (due_ns / dt_ns_) % ticks_per_frame_ == 0;
  if (core_.hasCamera()) {
    if (opt_.lockstep) {
      if (camera_tick) expect = due_ns;
    } else if (newest_seen_ns_ && stamp_ns - *newest_seen_ns_ <= 5 * frame_ns) {
      expect = stamp_ns - stamp_ns % frame_ns;
    }
  }
  auto has = [&] {
    return std::any_of(pending_.begin(), pending_.end(),
                       [&](const auto& m) { return dds::toNanoseconds(m.stamp()) >= *expect; });
  };
  // (Lockstep waited in readyInLockstep, off the receive thread's back.)
  if (!opt_.lockstep && expect && (!newest_seen_ns_ || *expect > *newest_seen_ns_) && !has()) {
    const double wait = opt_.realtime_wait.value_or(0.9 * static_cast<double>(dt_ns_) * 1e-9);
    const auto deadline = Clock::now() + std::chrono::microseconds(std::llround(wait * 1e6));
    while (!has() && Clock::now() < deadline && !shutdown_.requested())
      if (auto m = observations_.waitForSample(
              std::min<Clock::duration>(deadline - Clock::now(), std::chrono::milliseconds(20))))
        pending_.push_back(std::move(*m));
  }
  for (const auto& m : pending_)
    newest_seen_ns_ = std::max(newest_seen_ns_.value_or(dds::toNanoseconds(m.stamp())),
                               dds::toNanoseconds(m.stamp()));
  std::optional<visform::msg::Observations> use;
  if (opt_.lockstep) {
    std::vector<visform::msg::Observations> later;
    for (auto& m : pending_) {
      const std::int64_t s = dds::toNanoseconds(m.stamp());
      if (s > due_ns)
        later.push_back(std::move(m));  // a later frame's: keep for its tick
      else if (camera_tick && s == due_ns)
        use = std::move(m);
    }
    pending_ = std::move(later);
  } else {
    for (auto& m : pending_)
      if (!use || dds::toNanoseconds(m.stamp()) >= dds::toNanoseconds(use->stamp()))
        use = std::move(m);
    pending_.clear();
  }
  if (!use) return std::nullopt;
  used_frame_ns_ = dds::toNanoseconds(use->stamp());
  used_frame_pan_ = use->pan();
  std::vector<Seen> seen;
  for (const auto& r : use->robots())
    seen.push_back({static_cast<int>(r.robot_id()), r.ell(), r.alpha(), r.theta()});
  return seen;
}

int ControllerApp::run() {
  std::cout << "controller robot" << opt_.robot << ": " << toString(core_.mode()) << ", "
            << (opt_.lockstep ? "lockstep" : "realtime") << ", domain " << participant_.domain()
            << (opt_.delayed_actuation ? ", delayed actuation (law on the last command sent)" : "")
            << std::endl;
  last_mode_ = core_.mode();
  // A robot with a camera first waits for its vision service; only then does cmd_vel
  // exist, and so the world's start-up check covers that discovery too.
  if (core_.hasCamera()) waitForVision();
  if (shutdown_.requested()) return 0;
  cmd_.emplace(participant_.makeWriter<geometry_msgs::msg::dds_::TwistStamped_PubSubType>(
      dds::topics::cmdVel(opt_.robot), dds::qos::cmdVel()));
  // Each odometry sample is answered on the reader's own receive thread: a
  // thread of ours waking for it would cost a context switch per control
  // tick (the swarm's main cost on few cores); the observations reader has a
  // receive thread of its own (receive_thread_per_reader), so frameFor may wait
  // there. This thread only writes the status.
  odom_.onData([this] { pump_.kick(); });
  // Lockstep: a tick held for its frame's observations is answered when they come.
  if (opt_.lockstep && core_.hasCamera()) observations_.onData([this] { pump_.kick(); });
  dds::serve(
      pump_, shutdown_, status_,
      [this] {
        if (trace_.is_open()) trace_.flush();  // a killed service loses at most a status period
        watchWorld();
        return dds::ServiceState{last_stamp_.value_or(0), toString(core_.mode()),
                                 last_status_ == "ok" ? "" : last_status_};
      },
      [this] {  // each waits for a running call
        odom_.onData({});
        observations_.onData({});
      });
  return 0;
}

void ControllerApp::watchWorld() {
  // The world gone (its odometry writer unmatched: it stopped, or its
  // participant's lease ran out after a kill): nothing will read a command
  // again, and a robot whose world is gone must not keep its last one. The
  // last command is a zero, then the service ends by itself (exit 0).
  // After dds::kWorldGoneGrace: at a run's normal end the launcher's SIGTERM
  // comes first (a service ending by itself then would meet it in its teardown).
  if (odom_.matchedWriters() > 0) {
    world_seen_ = true;
    world_gone_since_.reset();
    return;
  }
  if (!world_seen_ || shutdown_.requested()) return;
  if (!world_gone_since_) world_gone_since_ = Clock::now();
  if (Clock::now() < *world_gone_since_ + dds::kWorldGoneGrace) return;
  if (cmd_) {
    geometry_msgs::msg::dds_::TwistStamped_ zero;
    zero.header().stamp(dds::toTime(last_stamp_.value_or(0)));
    zero.header().frame_id("robot" + std::to_string(opt_.robot) + "/base_link");
    cmd_->write(zero);
  }
  std::cout << "controller robot" << opt_.robot
            << ": world gone (no odometry writer; its lease ran out or it stopped): holding zero "
               "commands, exiting"
            << std::endl;
  shutdown_.request();
}

void ControllerApp::onOdometry() {
  if (!opt_.lockstep) {
    while (!shutdown_.requested())
      if (auto odom = odom_.take())
        answer(*odom);
      else
        break;
    return;
  }
  // Lockstep never waits here, on a receive thread that would then take no
  // more odometry: a camera tick whose observations are still to come stays
  // in inbox_, and this runs again when they come (the observations'
  // onData) or at run()'s next kick (100 ms, for the bound).
  while (auto odom = odom_.take()) {
    const std::int64_t stamp_ns = dds::readOdometry(*odom).stamp_ns;
    if (!inbox_.empty() && dds::readOdometry(inbox_.back()).stamp_ns == stamp_ns)
      continue;  // the world sent a tick we hold again: it is answered once ready
    if (inbox_.empty()) held_since_ = Clock::now();
    inbox_.push_back(std::move(*odom));
  }
  while (!inbox_.empty() && !shutdown_.requested()) {
    const std::int64_t stamp_ns = dds::readOdometry(inbox_.front()).stamp_ns;
    const bool answered_before = last_stamp_ && stamp_ns <= *last_stamp_;
    if (!answered_before && !readyInLockstep(stamp_ns)) return;
    answer(inbox_.front());
    inbox_.pop_front();
    held_since_ = Clock::now();
  }
}

bool ControllerApp::readyInLockstep(std::int64_t stamp_ns) {
  // The world holds the tick for our cmd_vel up to its command timeout (the
  // first tick and a restarted service's first answers longer); waiting
  // here at least as long means that whether the frame was used never
  // depends on how fast the vision service was when the world got the
  // answer in time. The world going on without us (it declared the robot
  // dead, its vision killed, say) shows as a later tick's odometry.
  const std::int64_t due_ns = stamp_ns - latency_ns_;
  const bool camera_tick = due_ns >= 0 && (due_ns / dt_ns_) % ticks_per_frame_ == 0;
  if (!core_.hasCamera() || !camera_tick) return true;
  for (auto& m : observations_.takeAll()) pending_.push_back(std::move(m));
  if (std::any_of(pending_.begin(), pending_.end(),
                  [&](const auto& m) { return dds::toNanoseconds(m.stamp()) >= due_ns; }))
    return true;
  if (std::any_of(inbox_.begin(), inbox_.end(), [&](const dds::OdometryMsg& o) {
        return dds::readOdometry(o).stamp_ns > stamp_ns;
      }))
    return true;
  if (Clock::now() < held_since_ + std::chrono::duration<double>(observation_wait_s_)) return false;
  if (overdue_++ % 100 == 0)
    std::cerr << "controller robot" << opt_.robot << ": no observations for the frame of t="
              << static_cast<double>(due_ns) * 1e-9 << " s within " << observation_wait_s_
              << " s; going on without (" << overdue_ << " so far)\n";
  return true;
}

void ControllerApp::waitForVision() {
  // Before cmd_vel exists: the vision service's writer, so that the first
  // frame's observations are not missed (lockstep determinism). The world's
  // start-up check waits for every robot's cmd_vel writer, so this
  // discovery is part of start-up, not of the run's first tick (a slow
  // match there would stall the run). At most dds::qos::kFirstAnswerWait,
  // in slices that see a shutdown (a SIGTERM must end the service at once,
  // before the launcher's SIGKILL).
  const auto start = Clock::now();
  bool said = false;
  while (!observations_.waitForWriters(1, std::chrono::milliseconds(100))) {
    if (shutdown_.requested()) return;
    const auto waited = Clock::now() - start;
    if (!said && waited >= std::chrono::seconds(1)) {
      std::cerr << "controller robot" << opt_.robot
                << ": waiting for the vision service's observations writer\n";
      said = true;
    }
    if (waited >= dds::qos::kFirstAnswerWait) {
      std::cerr << "controller robot" << opt_.robot << ": no observations writer after "
                << dds::qos::kFirstAnswerWait.count() << " s (vision not up?); going on without\n";
      return;
    }
  }
  if (said)
    std::cerr << "controller robot" << opt_.robot << ": observations writer matched after "
              << std::chrono::duration<double>(Clock::now() - start).count() << " s\n";
}

void ControllerApp::logSafety(double t) {
  const control::SafetyOutcome& s = core_.safety();
  if (!safety_log_.is_open() || s.active == safety_active_) return;
  safety_active_ = s.active;
  // Flushed at once: a killed controller's interventions are in its log.
  safety_log_ << t << ',' << (s.active ? "start" : "end") << ','
              << (s.closest ? std::to_string(*s.closest) : "") << ',' << s.min_distance << '\n'
              << std::flush;
}

void ControllerApp::answer(const dds::OdometryMsg& odom) {
  const dds::OdometryReading reading = dds::readOdometry(odom);
  const std::int64_t stamp_ns = reading.stamp_ns;
  // The world sends a tick's odometry again while it misses our command
  // (best effort, dds::qos::odom): answer with the same command.
  if (stamp_ns == last_stamp_ && last_cmd_) cmd_->write(*last_cmd_);
  if (last_stamp_ && stamp_ns <= *last_stamp_) return;  // repeated or out of order
  // A first tick after t = 0: started mid-run (a restart, or a late start in
  // realtime). The odometry's pose is the robot's, the start pose is not.
  if (!last_stamp_ && stamp_ns > 0) core_.resume(dds::readOdometryPose(odom));
  last_stamp_ = stamp_ns;
  const auto frame = frameFor(stamp_ns);
  const int corrections_before = core_.corrections();
  const control::Command c =
      core_.step(static_cast<double>(stamp_ns) * 1e-9, reading.v, reading.omega, frame,
                 used_frame_pan_);
  const std::string status = core_.statusText();
  if (core_.corrections() != corrections_before)
    std::cerr << "controller robot" << opt_.robot << ": t=" << stamp_ns * 1e-9 << " s: " << status
              << '\n';
  // A fallback names its leader and place: the launcher puts them on the
  // mode line of faults.jsonl, and fault_report measures the re-settling on them.
  const auto fallback = core_.mode() == Mode::LfFallback ? core_.fallbackLeader() : std::nullopt;
  if (core_.mode() != last_mode_ || fallback != last_fallback_ ||
      (opt_.verbose && status != last_status_)) {
    std::cout << "controller robot" << opt_.robot << ": t=" << stamp_ns * 1e-9 << " s: mode "
              << toString(core_.mode()) << ", " << status;
    if (fallback)
      std::cout << " (place: ell " << core_.fallbackPlace().ell_d << " m, alpha "
                << core_.fallbackPlace().second_d << " rad, d " << core_.cameraOffset() << " m)";
    std::cout << std::endl;
    last_mode_ = core_.mode();
    last_fallback_ = fallback;
  }
  last_status_ = status;
  logSafety(static_cast<double>(stamp_ns) * 1e-9);
  geometry_msgs::msg::dds_::TwistStamped_ msg;
  msg.header().stamp(odom.header().stamp());
  msg.header().frame_id("robot" + std::to_string(opt_.robot) + "/base_link");
  msg.twist().linear().x(c.v);
  msg.twist().angular().z(c.w);
  cmd_->write(msg);
  last_cmd_ = std::move(msg);
  if (trace_.is_open() && used_frame_ns_ && core_.hasCamera())
    trace_ << stamp_ns << ',' << *used_frame_ns_ << '\n';
}

}  // namespace visform::controller_service
