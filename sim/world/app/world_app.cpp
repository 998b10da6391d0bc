#include "world_app.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <thread>

#include "scenario_setup.hpp"
#include "visform/core/error.hpp"
#include "visform/dds/odometry.hpp"
#include "visform/metrics/summary.hpp"

namespace visform::world {

using Clock = std::chrono::steady_clock;

namespace {

std::vector<std::string> allPartitions(const scenario::Scenario& sc) {
  std::vector<std::string> p{std::string(dds::topics::kWorldPartition)};
  for (const auto& r : sc.robots) p.push_back(dds::topics::robotPartition(r.id));
  return p;
}

// Every robot's services send to the world: it receives over UDP so that a
// service killed inside the world's shared-memory port lock cannot stall the
// whole swarm (dds::TransportOptions::receive_over_udp). An XML profile
// (VISFORM_DDS_PROFILE) decides transports and locators itself.
dds::ParticipantOptions worldParticipantOptions(const scenario::Scenario& sc) {
  dds::ParticipantOptions o = dds::namedOptions("world", allPartitions(sc));
  o.transport.receive_over_udp = true;
  return o;
}

std::string fmt(double x, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << x;
  return s.str();
}

std::string seconds(std::int64_t ns) { return fmt(static_cast<double>(ns) * 1e-9, 3); }

ProtocolConfig protocol(const scenario::Scenario& sc, const WorldOptions& opt) {
  ProtocolConfig p = protocolFromScenario(sc, opt.lockstep);
  p.command_timeout_s = opt.command_timeout;
  // The first tick waits longer. A follower's controller creates its cmd_vel
  // writer only once its vision service's writer has matched (up to
  // dds::qos::kFirstAnswerWait), so waitForServices covers that discovery;
  // but a match seen on our side is not yet one on the peer's, and the
  // first answers come while the peers finish matching each other (under
  // load in CI, seconds). Declaring a robot dead at t = 0 for that would
  // make the run depend on discovery timing.
  p.first_tick_grace_s = static_cast<double>(dds::qos::kFirstAnswerWait.count());
  p.rejoin_grace_s = p.first_tick_grace_s;
  return p;
}

// The robots whose frames are drawn: with vision in the loop, those with
// leaders, and the formation leaders too when their safety filter runs
// (safety.leaders).
std::vector<int> cameras(const scenario::Scenario& sc, bool oracle) {
  std::vector<int> out;
  if (oracle) return out;
  const bool leaders = sc.safety.enabled && sc.safety.leaders;
  for (const auto& r : sc.robots)
    if (leaders || !sc.graph.leadersOf(r.id).empty()) out.push_back(r.id);
  return out;
}

// The processes and cameras faults may target; with --measure oracle no
// vision service runs and no frames are drawn.
std::vector<std::string> faultTargets(const scenario::Scenario& sc, bool oracle) {
  std::vector<std::string> out;
  for (auto& n : scenario::faultTargets(sc))
    if (!oracle || (n.find("/vision") == std::string::npos && n.find("/camera") == std::string::npos))
      out.push_back(std::move(n));
  return out;
}

metrics::RunInfo runInfo(const scenario::Scenario& sc, const WorldOptions& opt) {
  const ProtocolConfig p = protocolFromScenario(sc, opt.lockstep);
  metrics::RunInfo i;
  i.tool = "visform-world";
  i.scenario = sc.name;
  i.scenario_file = sc.path;
  i.seed = sc.seed;
  i.mode = opt.lockstep ? "lockstep" : "realtime";
  i.measure = opt.oracle ? "oracle" : "vision";
  i.dt = sc.time.dt;
  i.duration = sc.time.duration;
  i.camera_period = sc.time.dt * p.ticks_per_frame;
  i.camera_latency = static_cast<double>(p.latency_ns) * 1e-9;
  i.physics_rate = sc.world.physics_rate;
  i.scheduling = opt.scheduling;
  if (opt.oracle)
    i.note =
        "ORACLE MEASUREMENTS: observations computed by the world from true poses, no vision in the "
        "loop";
  return i;
}

}  // namespace

WorldApp::WorldApp(const scenario::Scenario& sc, WorldOptions options,
                   const dds::ShutdownSignal& shutdown)
    : sc_(sc),
      opt_(std::move(options)),
      shutdown_(shutdown),
      folder_(opt_.out_dir, runInfo(sc, opt_)),
      core_(setupFromScenario(sc), protocol(sc, opt_), cameras(sc, opt_.oracle)),
      participant_(worldParticipantOptions(sc)),
      clock_(participant_.makeWriter<rosgraph_msgs::msg::dds_::Clock_PubSubType>(
          std::string(dds::topics::kClock), dds::qos::clock())),
      ground_truth_(participant_.makeWriter<visform::msg::GroundTruthPubSubType>(
          std::string(dds::topics::kGroundTruth), dds::qos::groundTruth(),
          {std::string(dds::topics::kWorldPartition)})),
      faults_(sc.faults, faultTargets(sc, opt_.oracle), core::Rng(sc.seed).fork(0xFA171),
              core_.config().dt_ns, std::llround(sc.time.duration / sc.time.dt) * core_.config().dt_ns),
      fault_link_(opt_.fault_fds, folder_.file("faults.jsonl")) {
  log_file_.open(folder_.file("world.log"));
  if (!log_file_) throw core::Error("cannot write " + folder_.file("world.log"));
  for (const auto& r : sc.robots) {
    robots_.push_back(std::make_unique<RobotIo>(participant_, r.id, sc.graph.leadersOf(r.id),
                                                opt_.lockstep, opt_.oracle, core_.hasCamera(r.id)));
  }
  if (const auto ids = cameras(sc, opt_.oracle); !ids.empty())
    frames_ = std::make_unique<FramePipeline>(
        sc, ids,
        [this](int id, const sensor_msgs::msg::dds_::Image_& frame) {
          for (auto& io : robots_)
            if (io->id == id) io->image->write(frame);
          trace(id, "frame", dds::toNanoseconds(frame.header().stamp()));
        },
        2, opt_.lockstep ? 0 : 19);
  csv_ = std::make_unique<GroundTruthCsv>(folder_.file("ground_truth.csv"), core_.world().ids());
  trajectory_.ids = core_.world().ids();
  const double latency_s = static_cast<double>(core_.config().latency_ns) * 1e-9;
  log("world: scenario " + sc.name + ", " + std::to_string(sc.robots.size()) + " robots, " +
      (opt_.lockstep ? "lockstep" : "realtime") + ", measure " +
      (opt_.oracle ? "ORACLE" : "vision") + ", domain " + std::to_string(participant_.domain()) +
      ", run folder " + folder_.dir());
  if (latency_s > 0)
    log("world: camera.latency " + fmt(latency_s, 3) +
        " s: each frame is used that much after it was taken");
  else if (sc.camera.latency > 0)
    log("world: camera.latency ignored in realtime (the latency there is real)");
}

WorldApp::~WorldApp() = default;

void WorldApp::log(const std::string& line) {
  std::cout << line << std::endl;
  log_file_ << line << '\n';
  log_file_.flush();
}

std::vector<std::string> WorldApp::waitForServices() {
  // A robot is ready when its controller reads odometry and writes cmd_vel
  // (and, with vision, its vision service reads the camera and writes pan
  // commands). One deadline for all robots together.
  const auto waiting_since = Clock::now();
  const auto deadline =
      waiting_since + std::chrono::milliseconds(std::llround(opt_.startup_timeout * 1e3));
  auto deadline_now = deadline;
  auto next_note = Clock::now() + std::chrono::seconds(5);
  std::vector<std::string> missing;
  std::vector<std::string> unmatched;  // "robot7/controller"
  std::map<std::string, int> restarts;
  std::map<std::string, std::vector<int>> fresh;  // restarted: totals before
  auto last_progress = waiting_since;
  std::size_t last_count = std::numeric_limits<std::size_t>::max();
  const auto stall = std::chrono::milliseconds(std::llround(opt_.startup_stall * 1e3));
  for (;;) {
    missing.clear();
    unmatched.clear();
    for (const auto& io : robots_) {
      const auto m = io->missing();
      if (m.empty()) continue;
      std::string what = "robot" + std::to_string(io->id) + " (";
      for (std::size_t k = 0; k < m.size(); ++k) {
        what += (k ? ", " : "") + m[k];
        unmatched.push_back("robot" + std::to_string(io->id) + "/" + m[k]);
      }
      missing.push_back(what + ")");
    }
    // A restarted service counts once its new process matched (staleRestarts).
    for (const auto& target : staleRestarts(fresh))
      if (std::find(unmatched.begin(), unmatched.end(), target) == unmatched.end()) {
        unmatched.push_back(target);
        missing.push_back(target + " (its new process)");
      }
    const auto now = Clock::now();
    if (unmatched.size() < last_count) last_progress = now;
    last_count = unmatched.size();
    // With --startup-stall, a start-up that still progresses is not cut off.
    if (stall.count() > 0) deadline_now = std::max(deadline_now, last_progress + 2 * stall);
    if (missing.empty() || now >= deadline_now || shutdown_.requested()) break;
    if (stall.count() > 0 && fault_link_.connected() && now - last_progress >= stall &&
        restartUnmatched(unmatched, restarts, fresh) > 0) {
      last_progress = Clock::now();
      deadline_now = std::max(deadline_now, last_progress + 2 * stall);
      continue;
    }
    if (now >= next_note) {
      log("world: still waiting for " + std::to_string(missing.size()) + " robots' services");
      next_note = now + std::chrono::seconds(5);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (!missing.empty()) return missing;
  // The end of discovery as the world sees it (multi-host benchmarks time it).
  log("world: every robot's services matched after " +
      fmt(std::chrono::duration<double>(Clock::now() - waiting_since).count(), 3) + " s");
  // Matched on our side does not mean the peer matched us: give discovery a beat.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  core_.start(Clock::now());
  return {};
}

void WorldApp::recordTruth(std::int64_t stamp_ns) {
  const auto truth = core_.world().truth();
  const double t = static_cast<double>(stamp_ns) * 1e-9;
  csv_->write(t, truth);
  std::vector<metrics::RobotSample> row;
  visform::msg::GroundTruth gt;
  gt.stamp(dds::toTime(stamp_ns));
  gt.tick(static_cast<std::uint64_t>(core_.world().tick()));
  for (const auto& r : truth) {
    row.push_back({r.pose.x, r.pose.y, r.pose.theta, r.v, r.w, r.alive});
    visform::msg::RobotState s;
    s.robot_id(static_cast<std::uint32_t>(r.id));
    s.x(r.pose.x);
    s.y(r.pose.y);
    s.theta(r.pose.theta);
    s.v(r.v);
    s.omega(r.w);
    s.pan(r.pan);
    s.alive(r.alive);
    gt.robots().push_back(s);
  }
  trajectory_.append(t, std::move(row));
  ground_truth_.write(gt);
}

void WorldApp::publishTick(std::int64_t stamp_ns, bool camera_tick) {
  World& world = core_.world();
  const auto stamp = dds::toTime(stamp_ns);
  const auto truth = world.truth();
  const std::vector<CameraShot> shots =
      camera_tick ? core_.cameraTick(stamp_ns) : std::vector<CameraShot>{};
  // Dead robots keep their sensors: a restarted service finds its topics live.
  for (auto& io : robots_) {
    const Odometry o = world.odometry(io->id);
    if (stamp_ns > 0)
      io->dead_reckoning.advance(io->last_rates.v, io->last_rates.w,
                                 static_cast<double>(core_.config().dt_ns) * 1e-9);
    io->last_rates = o;
    io->last_odom = dds::makeOdometry(io->id, {stamp_ns, o.v, o.w}, io->dead_reckoning.pose());
    if (core_.odometryDue(io->id, stamp_ns)) io->odom.write(io->last_odom);
    if (!camera_tick) continue;
    if (io->observations)
      io->observations->write(oracleObservations(io->id, io->leaders, truth,
                                                 world.cameraOffset(io->id), stamp_ns, frame_seq_));
    if (!io->image) continue;
    // Pan state only with a frame: the vision service needs it for the frame's
    // tick (and the window it lies in), and every message wakes the reading process.
    const auto shot = std::find_if(shots.begin(), shots.end(),
                                   [&](const CameraShot& s) { return s.id == io->id; });
    io->pan.write(panState(stamp_ns, world.truth(io->id), shot->window));
  }
  // Frames after every robot's odometry and pan state of this tick (the
  // vision service pairs a frame with its tick's pan).
  if (camera_tick && frames_) {
    std::vector<FramePipeline::Shot> draw;
    for (const CameraShot& s : shots)
      if (s.draw) draw.push_back({s.id, s.window, faults_.frame(s.id, stamp_ns)});
    if (frames_->submit(stamp_ns, truth, std::move(draw), opt_.lockstep))
      core_.framesSent(stamp_ns, shots);
    else
      core_.framesDropped();
  }
  if (camera_tick) ++frame_seq_;
  rosgraph_msgs::msg::dds_::Clock_ clock;
  clock.clock(stamp);
  clock_.write(clock);
}

bool WorldApp::takeCommand(RobotIo& io, const geometry_msgs::msg::dds_::TwistStamped_& cmd) {
  const VelocityCommand c = toVelocityCommand(cmd);
  const bool applied = core_.onCommand(io.id, c, Clock::now());
  if (applied && (!std::isfinite(c.v) || !std::isfinite(c.w)))
    log("world: robot" + std::to_string(io.id) + " sent a non-finite cmd_vel; braking");
  return applied;
}

void WorldApp::takePanCommands(RobotIo& io) {
  while (auto m = io.pan_cmd.take()) core_.onPanCommand(io.id, toPanCommand(*m));
}

void WorldApp::gatherLockstep(std::int64_t stamp_ns, bool first_tick) {
  // Every live robot must answer this tick: cmd_vel stamped now, and with
  // vision in the loop the pan command of the frame due now (the frame of
  // this tick, or camera.latency earlier), so pan is deterministic. Odometry
  // and cmd_vel are best effort (dds::qos::odom): while a robot's command
  // is missing its odometry is sent again (the core says when); its
  // controller answers a repeated tick with the same command, so a lost
  // sample costs time, never a different result.
  for (auto& io : robots_) {
    const auto asked = Clock::now();
    core_.expect(io->id, stamp_ns, asked, first_tick);
    if (!core_.waiting(io->id)) {  // dead: its answers may revive it
      takePanCommands(*io);
      while (auto m = io->cmd.take()) takeCommand(*io, *m);
      continue;
    }
    while (!shutdown_.requested()) {
      takePanCommands(*io);
      while (auto m = io->cmd.take()) takeCommand(*io, *m);
      if (core_.answered(io->id)) break;
      const auto now = Clock::now();
      const auto restarted = core_.rejoining(io->id);
      const WorldCore::Poll step = core_.poll(io->id, now);
      if (step == WorldCore::Poll::Dead) {
        // The bound of holding the tick for a restarted process: a fault
        // event of its own (the start that never came), then the run goes on.
        for (const auto& service : restarted)
          fault_link_.record({{"t", static_cast<double>(stamp_ns) / 1e9},
                              {"kind", "rejoin_timeout"},
                              {"target", "robot" + std::to_string(io->id) + "/" + service},
                              {"wait_s", std::chrono::duration<double>(now - asked).count()}});
        break;
      }
      if (step == WorldCore::Poll::ResendOdometry) io->odom.write(io->last_odom);
      // Whichever arrives first wakes us; the other reader is polled right after.
      if (!core_.hasCommand(io->id)) {
        const auto wait =
            std::min<Clock::duration>(core_.deadline(io->id) - now, std::chrono::milliseconds(5));
        if (auto m = io->cmd.waitForSample(wait)) takeCommand(*io, *m);
      } else {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
    }
    // A stall of a second or more is worth a line: it costs the run's
    // real-time factor and would otherwise leave no trace.
    if (const double waited = std::chrono::duration<double>(Clock::now() - asked).count();
        core_.answered(io->id) && waited >= 1.0)
      log("world: robot" + std::to_string(io->id) + " answered t=" + seconds(stamp_ns) +
          " s after " + fmt(waited, 1) + " s");
  }
}

void WorldApp::gatherRealtime() {
  for (std::size_t k = 0; k < robots_.size(); ++k) {
    auto& io = robots_[k];
    const bool alive = core_.world().alive(io->id);
    // A dead robot's pan commands wait in its reader: the newest is taken
    // once a command revived it.
    if (alive)
      if (auto m = io->pan_cmd.takeLatest()) core_.onPanCommand(io->id, toPanCommand(*m));
    auto m = io->cmd.takeLatest();
    if (k < command_delay_.size()) {
      const auto now = Clock::now();
      if (m) command_delay_[k].push(std::move(*m), now);
      m = command_delay_[k].takeLatest(now);
    }
    if (m && takeCommand(*io, *m) && alive)
      trace(io->id, "apply", dds::toNanoseconds(m->header().stamp()));
    core_.poll(io->id, Clock::now());
  }
}

void WorldApp::trace(int robot, const char* event, std::int64_t stamp_ns) {
  std::lock_guard lock(timing_mutex_);
  if (!timing_.is_open()) return;
  const auto mono = std::chrono::duration_cast<std::chrono::nanoseconds>(
                        std::chrono::steady_clock::now().time_since_epoch())
                        .count();
  timing_ << robot << ',' << event << ',' << stamp_ns << ',' << mono << '\n';
}

void WorldApp::drainEvents() {
  for (auto& e : core_.world().takeEvents()) {
    log("event " + describe(e));
    if (e.kind == "dead" || e.kind == "revived")
      fault_link_.record({{"t", std::round(e.t * 1e6) / 1e6}, {"kind", e.kind}, {"robots", e.robots}, {"detail", e.detail}});
    events_.push_back({e.t, e.kind, e.robots, e.detail});
  }
}

void WorldApp::writeStatus(metrics::RunState state, double rtf, const std::string& error) {
  metrics::RunStatus s;
  s.state = state;
  s.t = core_.world().time();
  s.duration = sc_.time.duration;
  s.tick = core_.world().tick();
  s.rtf = rtf;
  for (int id : core_.world().ids()) (core_.world().alive(id) ? s.alive : s.dead).push_back(id);
  s.events = events_.size();
  if (!error.empty()) s.error = error;
  folder_.writeStatus(s);
}

void WorldApp::finish(bool interrupted, double wall_s) {
  if (frames_) frames_->waitIdle();
  csv_->flush();
  {
    std::lock_guard lock(timing_mutex_);
    if (timing_.is_open()) timing_.flush();
  }
  const ProtocolCounts& n = core_.counts();
  if (n.odom_resends > 0)
    log("world: odometry sent again " +
        (n.odom_resends == 1 ? std::string("once") : std::to_string(n.odom_resends) + " times") +
        " (a robot's cmd_vel was late or lost)");
  if (n.frames_whole + n.frames_windowed > 0)
    log("world: " + std::to_string(n.frames_whole + n.frames_windowed) + " frames drawn, " +
        std::to_string(n.frames_windowed) + " of them in the window their vision asked for");
  if (n.frames_dropped > 0)
    log("world: " + std::to_string(n.frames_dropped) +
        " camera ticks dropped: the renderer was still drawing the previous one");
  folder_.writeEvents(events_);
  const auto errors = metrics::computeErrors(sc_, trajectory_);
  metrics::writeErrorsCsv(folder_.file("errors.csv"), trajectory_, errors);
  const auto summary = metrics::summarize(sc_, trajectory_, errors);
  metrics::RunOutcome outcome;
  outcome.events = events_.size();
  outcome.wall_time_s = wall_s;
  if (interrupted) outcome.interrupted_at_s = core_.world().time();
  if (frames_) outcome.frames = {n.frames_whole, n.frames_windowed, n.frames_dropped};
  folder_.writeSummary(summary, outcome);
  log(metrics::formatTable(summary));
}

int WorldApp::run() {
  log("world: waiting for the robots' services (at most " + fmt(opt_.startup_timeout, 1) +
      " s) ...");
  const auto discovery_start = Clock::now();
  const auto missing = waitForServices();
  if (!missing.empty() && !shutdown_.requested()) {
    std::string who;
    for (const auto& m : missing) who += (who.empty() ? "" : ", ") + m;
    const std::string error = "services not up within " + fmt(opt_.startup_timeout, 1) +
                              " s: " + who +
                              " (start them first: visform-controller / visform-vision --robot K, "
                              "or deploy/swarm up)";
    log_file_ << "world: " << error << '\n';
    log_file_.flush();
    writeStatus(metrics::RunState::Failed, 0.0, error);
    std::cerr << "visform-world: " << error << '\n';
    return kExitServicesNotUp;
  }
  // How long discovery took (and, in secure mode, authentication): scripts/security_bench.
  log("world: every robot's services matched after " +
      fmt(std::chrono::duration<double>(Clock::now() - discovery_start).count(), 2) + " s");
  for (auto& io : robots_)
    if (io->info) io->info->write(frames_->info(io->id));
  if (dds::lossyLinksFromEnv())
    log("world: lossy links (VISFORM_DDS_LOSSY=1): frames and pan reliable with prompt repair");
  const std::int64_t dt_ns = core_.config().dt_ns;
  const std::int64_t last_tick = std::llround(sc_.time.duration / sc_.time.dt);
  if (!opt_.lockstep) {
    timing_.open(folder_.file("timing.csv"));
    timing_ << "robot,event,stamp_ns,mono_ns\n";
    if (opt_.command_delay > 0 || opt_.command_jitter > 0) {
      // One stream per robot from the scenario's seed: the same jitter every run.
      const core::Rng rng(sc_.seed);
      for (const auto& io : robots_)
        command_delay_.emplace_back(opt_.command_delay, opt_.command_jitter,
                                    rng.fork(0x6e657464656c6179ULL + static_cast<std::uint64_t>(io->id)));
      log("world: commands applied " + fmt(opt_.command_delay * 1e3, 1) + " ms (jitter " +
          fmt(opt_.command_jitter * 1e3, 1) + " ms) after they arrive (--command-delay)");
    }
  } else if (opt_.command_delay > 0 || opt_.command_jitter > 0) {
    log("world: --command-delay ignored in lockstep (it changes the wall time, never a result)");
  }
  World& world = core_.world();
  wall_start_ = Clock::now();
  auto next_progress = wall_start_;
  bool interrupted = false;
  for (std::int64_t n = 0;; ++n) {
    const std::int64_t stamp_ns = n * dt_ns;
    recordTruth(stamp_ns);
    if (n >= last_tick) break;
    if (shutdown_.requested()) {
      interrupted = true;
      break;
    }
    applyFaults(stamp_ns);
    publishTick(stamp_ns, core_.isCameraTick(n));
    if (opt_.lockstep) {
      gatherLockstep(stamp_ns, n == 0);
      world.advance();
    } else {
      // Realtime: each physics step at its own wall time, the newest commands
      // taken just before it (a command acts within 1/physics_rate of arriving).
      const std::int64_t sub_ns = dt_ns / world.substeps();
      world.advance([&](int s) {
        std::this_thread::sleep_until(wall_start_ +
                                      std::chrono::nanoseconds(n * dt_ns + (s + 1) * sub_ns));
        gatherRealtime();
      });
    }
    drainEvents();
    const auto now = Clock::now();
    // status.json also at every whole simulated second: a run faster than
    // real time would otherwise pass whole seconds of sim time unreported,
    // and launchers and tests that act at a sim time watch this file.
    const bool sim_second = ((n + 1) * dt_ns) % 1'000'000'000 == 0;
    // A killed world (a fault) leaves its ground truth up to the last second.
    if (sim_second) csv_->flush();
    if (now >= next_progress || sim_second) {
      const double wall = std::chrono::duration<double>(now - wall_start_).count();
      const double rtf = wall > 0 ? world.time() / wall : 0.0;
      writeStatus(metrics::RunState::Running, rtf);
      if (now >= next_progress) {
        log("world: t=" + fmt(world.time(), 2) + " s / " + fmt(sc_.time.duration, 1) +
            " s, real-time factor " + fmt(rtf, 2));
        next_progress = now + std::chrono::milliseconds(std::llround(opt_.progress_period * 1e3));
      }
    }
  }
  const double wall = std::chrono::duration<double>(Clock::now() - wall_start_).count();
  const double rtf = wall > 0 ? world.time() / wall : 0.0;
  log("world: " + std::string(interrupted ? "interrupted" : "done") + " at t=" +
      fmt(world.time(), 2) + " s, wall " + fmt(wall, 2) + " s, real-time factor " + fmt(rtf, 2));
  finish(interrupted, wall);
  writeStatus(interrupted ? metrics::RunState::Interrupted : metrics::RunState::Done, rtf);
  return 0;
}

}  // namespace visform::world
