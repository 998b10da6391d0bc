#include "world_app.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "scenario_setup.hpp"
#include "visform/core/error.hpp"
#include "visform/dds/odometry.hpp"
#include "visform/model/dead_reckoning.hpp"
#include "visform/metrics/summary.hpp"
#include "visform/world/oracle.hpp"

namespace visform::world {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct WorldApp::RobotIo {
  int id = 0;
  std::vector<int> leaders;  // formation leaders of this robot (oracle observations)
  dds::Writer<nav_msgs::msg::dds_::Odometry_PubSubType> odom;
  dds::Writer<visform::msg::PanPubSubType> pan;
  dds::Reader<geometry_msgs::msg::dds_::TwistStamped_PubSubType> cmd;
  dds::Reader<visform::msg::PanPubSubType> pan_cmd;
  std::optional<dds::Writer<visform::msg::ObservationsPubSubType>> observations;   // oracle
  std::optional<dds::Writer<sensor_msgs::msg::dds_::Image_PubSubType>> image;      // vision
  std::optional<dds::Writer<sensor_msgs::msg::dds_::CameraInfo_PubSubType>> info;  // vision
  dds::OdometryMsg last_odom;  // this tick's, sent again while its command is missing
  model::DeadReckoning dead_reckoning;  // the pose in last_odom
  Odometry last_rates;                  // the rates it is advanced with to the next tick
  Clock::time_point last_command = Clock::now();
  std::int64_t commands = 0;
  std::int64_t last_pan_answer_ns = -1;  // newest pan command seen while dead (revival)
  // Frames in flight: the newest frame sent and the newest one its vision
  // answered (a pan command carries the frame's stamp).
  std::int64_t frame_sent_ns = -1;
  std::int64_t frame_answered_ns = -1;
  // Lockstep: frames whose pan command the world still waits for (oldest
  // first; with camera.latency one period, the next frame is sent before the
  // last one's command is due), and the commands received, by frame stamp.
  std::deque<std::int64_t> pans_due;
  std::map<std::int64_t, visform::msg::Pan> pan_answers;
  // The readout window of its next frame: the one its vision asked for last
  // (clipped; all zeros = whole). A frame nobody answered, and a dead
  // robot's, is whole: a restarted vision service has no region yet.
  Window window;
  bool lastFrameUnanswered() const {
    return frame_sent_ns >= 0 && frame_answered_ns < frame_sent_ns;
  }
  void answered(std::int64_t frame_ns) {
    frame_answered_ns = std::max(frame_answered_ns, frame_ns);
  }
  bool frameDue(std::int64_t stamp_ns, std::int64_t probe_ns) const {
    return frame_sent_ns < 0 || frame_answered_ns >= frame_sent_ns ||
           stamp_ns - frame_sent_ns >= probe_ns;
  }

  // camera: with vision in the loop, the robot has leaders to look at (a
  // formation leader follows its trajectory blind: no frames, no vision service).
  RobotIo(dds::Participant& p, int robot, bool lockstep, bool oracle, bool camera)
      : id(robot),
        odom(p.makeWriter<nav_msgs::msg::dds_::Odometry_PubSubType>(
            dds::topics::odom(robot), dds::qos::odom(), {dds::topics::robotPartition(robot)})),
        pan(p.makeWriter<visform::msg::PanPubSubType>(dds::topics::pan(robot), dds::qos::pan(),
                                                      {dds::topics::robotPartition(robot)})),
        cmd(p.makeReader<geometry_msgs::msg::dds_::TwistStamped_PubSubType>(
            dds::topics::cmdVel(robot), dds::qos::cmdVel(), {dds::topics::robotPartition(robot)})),
        pan_cmd(p.makeReader<visform::msg::PanPubSubType>(dds::topics::panCommand(robot),
                                                          dds::qos::pan(),
                                                          {dds::topics::robotPartition(robot)})) {
    const std::vector<std::string> part{dds::topics::robotPartition(robot)};
    if (oracle) {
      observations.emplace(p.makeWriter<visform::msg::ObservationsPubSubType>(
          dds::topics::observations(robot), dds::qos::observations(), part));
    } else if (camera) {
      image.emplace(p.makeWriter<sensor_msgs::msg::dds_::Image_PubSubType>(
          dds::topics::image(robot), dds::qos::image(lockstep), part));
      info.emplace(p.makeWriter<sensor_msgs::msg::dds_::CameraInfo_PubSubType>(
          dds::topics::cameraInfo(robot), dds::qos::cameraInfo(), part));
    }
  }
};

namespace {

std::vector<std::string> allPartitions(const scenario::Scenario& sc) {
  std::vector<std::string> p{std::string(dds::topics::kWorldPartition)};
  for (const auto& r : sc.robots) p.push_back(dds::topics::robotPartition(r.id));
  return p;
}

// Every robot's services send to the world: it receives over UDP so that a
// service killed inside the world's shared-memory port lock cannot stall the
// whole swarm (dds::TransportOptions::receiveOverUdp). An XML profile
// (VISFORM_DDS_PROFILE) decides transports and locators itself.
dds::ParticipantOptions worldParticipantOptions(const scenario::Scenario& sc) {
  dds::ParticipantOptions o = dds::namedOptions("world", allPartitions(sc));
  o.transport.receiveOverUdp = true;
  return o;
}

std::string fmt(double x, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << x;
  return s.str();
}

}  // namespace

WorldApp::WorldApp(const scenario::Scenario& sc, WorldOptions options,
                   const dds::ShutdownSignal& shutdown)
    : sc_(sc),
      opt_(std::move(options)),
      shutdown_(shutdown),
      world_(setupFromScenario(sc)),
      ticks_per_frame_(scenario::ticksPerFrame(sc)),
      dt_ns_(std::llround(sc.time.dt * 1e9)),
      latency_ns_(opt_.lockstep ? scenario::latencyTicks(sc) * dt_ns_ : 0),
      participant_(worldParticipantOptions(sc)),
      clock_(participant_.makeWriter<rosgraph_msgs::msg::dds_::Clock_PubSubType>(
          std::string(dds::topics::kClock), dds::qos::clock())),
      ground_truth_(participant_.makeWriter<visform::msg::GroundTruthPubSubType>(
          std::string(dds::topics::kGroundTruth), dds::qos::groundTruth(),
          {std::string(dds::topics::kWorldPartition)})) {
  fs::create_directories(opt_.out_dir);
  log_file_.open(fs::path(opt_.out_dir) / "world.log");
  if (!log_file_)
    throw core::Error("cannot write " + (fs::path(opt_.out_dir) / "world.log").string());
  std::vector<int> cameras;  // robots whose frames are drawn
  for (const auto& r : sc.robots) {
    const auto leaders = sc.graph.leadersOf(r.id);
    auto io =
        std::make_unique<RobotIo>(participant_, r.id, opt_.lockstep, opt_.oracle, !leaders.empty());
    io->leaders = leaders;
    if (io->image) cameras.push_back(r.id);
    robots_.push_back(std::move(io));
  }
  if (!cameras.empty())
    frames_ = std::make_unique<FramePipeline>(
        sc, cameras,
        [this](int id, const sensor_msgs::msg::dds_::Image_& frame) {
          for (auto& io : robots_)
            if (io->id == id) io->image->write(frame);
          trace(id, "frame", dds::toNanoseconds(frame.header().stamp()));
        },
        2, opt_.lockstep ? 0 : 19);
  csv_ = std::make_unique<GroundTruthCsv>((fs::path(opt_.out_dir) / "ground_truth.csv").string(),
                                          world_.ids());
  trajectory_.ids = world_.ids();

  nlohmann::json run{{"scenario", sc.name},
                     {"scenario_file", sc.path},
                     {"seed", sc.seed},
                     {"mode", opt_.lockstep ? "lockstep" : "realtime"},
                     {"measure", opt_.oracle ? "oracle" : "vision"},
                     {"dt", sc.time.dt},
                     {"camera_period", sc.time.dt * ticks_per_frame_},
                     {"camera_latency", static_cast<double>(latency_ns_) * 1e-9},
                     {"physics_rate", sc.world.physics_rate},
                     {"duration", sc.time.duration},
                     {"scheduling", opt_.scheduling}};
  if (opt_.oracle)
    run["note"] =
        "ORACLE MEASUREMENTS: observations computed by the world from true poses, no vision in the "
        "loop";
  std::ofstream(fs::path(opt_.out_dir) / "run.json") << run.dump(2) << '\n';
  log("world: scenario " + sc.name + ", " + std::to_string(sc.robots.size()) + " robots, " +
      (opt_.lockstep ? "lockstep" : "realtime") + ", measure " +
      (opt_.oracle ? "ORACLE" : "vision") + ", domain " + std::to_string(participant_.domain()));
  if (latency_ns_ > 0)
    log("world: camera.latency " + fmt(static_cast<double>(latency_ns_) * 1e-9, 3) +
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

void WorldApp::waitForServices() {
  // A robot is ready when its controller reads odometry and writes cmd_vel
  // (and, with vision, its vision service reads the camera).
  const auto deadline =
      Clock::now() + std::chrono::milliseconds(std::llround(opt_.startup_timeout * 1e3));
  for (auto& io : robots_) {
    auto left = [&] {
      return std::chrono::duration_cast<std::chrono::milliseconds>(
          std::max(Clock::duration::zero(), deadline - Clock::now()));
    };
    bool ok = io->odom.waitForReaders(1, left()) && io->cmd.waitForWriters(1, left());
    if (ok && io->observations) ok = io->observations->waitForReaders(1, left());
    if (ok && io->image)
      ok = io->image->waitForReaders(1, left()) && io->pan.waitForReaders(1, left());
    if (ok && io->image) ok = io->pan_cmd.waitForWriters(1, left());
    if (!ok) {
      log("world: robot" + std::to_string(io->id) + " services not up after " +
          fmt(opt_.startup_timeout, 1) + " s");
      continue;
    }
    io->last_command = Clock::now();
    if (shutdown_.requested()) return;
  }
  // Matched on our side does not mean the peer matched us: give discovery a beat.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  for (auto& io : robots_) io->last_command = Clock::now();
}

void WorldApp::publishObservations(RobotIo& io, std::int64_t stamp_ns,
                                   const std::vector<RobotTruth>& truth) {
  auto find = [&](int id) -> const RobotTruth& {
    return *std::find_if(truth.begin(), truth.end(),
                         [&](const RobotTruth& t) { return t.id == id; });
  };
  const RobotTruth& self = find(io.id);
  visform::msg::Observations msg;
  msg.stamp(dds::toTime(stamp_ns));
  msg.observer(static_cast<std::uint32_t>(io.id));
  msg.frame_seq(static_cast<std::uint64_t>(frame_seq_));
  for (int leader : io.leaders) {
    const RobotTruth& l = find(leader);
    if (!l.alive) continue;  // a dead leader's process is gone: treat as not seen
    const OracleObservation o =
        oracleObservation(leader, l.pose, self.pose, world_.cameraOffset(io.id), self.pan);
    visform::msg::RobotObservation r;
    r.robot_id(static_cast<std::uint32_t>(leader));
    r.ell(o.ell);
    r.alpha(o.alpha);
    r.theta(o.theta);
    r.theta_t(o.theta_t);
    r.theta_m(o.theta_m);
    r.xc(o.xc);
    r.yc(o.yc);
    r.zc(o.zc);
    r.covariance({0, 0, 0, 0, 0, 0, 0, 0, 0});
    r.reprojection_error(0.0);
    msg.robots().push_back(r);
  }
  io.observations->write(msg);
}

void WorldApp::recordTruth(std::int64_t stamp_ns) {
  const auto truth = world_.truth();
  const double t = static_cast<double>(stamp_ns) * 1e-9;
  csv_->write(t, truth);
  std::vector<metrics::RobotSample> row;
  visform::msg::GroundTruth gt;
  gt.stamp(dds::toTime(stamp_ns));
  gt.tick(static_cast<std::uint64_t>(world_.tick()));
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
  const auto stamp = dds::toTime(stamp_ns);
  const auto truth = world_.truth();
  // Dead robots keep their sensors: a restarted service finds its topics live.
  for (auto& io : robots_) {
    const Odometry o = world_.odometry(io->id);
    if (stamp_ns > 0) io->dead_reckoning.advance(io->last_rates.v, io->last_rates.w, dt_ns_ * 1e-9);
    io->last_rates = o;
    io->last_odom = dds::makeOdometry(io->id, {stamp_ns, o.v, o.w}, io->dead_reckoning.pose());
    io->odom.write(io->last_odom);
    if (!camera_tick) continue;
    if (io->observations) publishObservations(*io, stamp_ns, truth);
    if (!io->image) continue;
    // Pan state only with a frame: the vision service needs it for the frame's
    // tick, and every message wakes the reading process.
    const RobotTruth self = world_.truth(io->id);
    visform::msg::Pan pan;
    pan.stamp(stamp);
    pan.angle(self.pan);
    pan.command(self.pan_command);
    if (!(opt_.lockstep && world_.alive(io->id)) && io->lastFrameUnanswered()) io->window = {};
    pan.window(io->window);  // of this tick's frame, if one is drawn
    io->pan.write(pan);
  }
  // Frames after every robot's odometry and pan state of this tick (the
  // vision service pairs a frame with its tick's pan).
  if (camera_tick && frames_) {
    // A camera sends a new frame only once its vision answered the last one,
    // or a second after it (a probe a restarted vision service answers). A
    // killed reader's shared-memory port keeps every frame pushed to it until
    // discovery drops it (the participant lease, 10 s): unbounded, 28 such
    // frames filled the world's 8 MB segment and starved the live robots'
    // cameras. (Three vision services killed at once in seven.yaml: no gap in
    // the others' frames, lockstep or realtime.) In lockstep a live
    // robot's vision answers every frame (or the robot is declared dead), so
    // its frames are always due: with camera.latency the last answer may
    // still be on its way.
    constexpr std::int64_t kProbeNs = 1'000'000'000;
    std::vector<RobotIo*> due;
    std::vector<FramePipeline::Shot> draw;
    for (auto& io : robots_) {
      if (!io->image) continue;
      const bool live = opt_.lockstep && world_.alive(io->id);
      if (live || io->frameDue(stamp_ns, kProbeNs)) {
        due.push_back(io.get());
        draw.push_back({io->id, io->window});
      }
    }
    if (frames_->submit(stamp_ns, truth, std::move(draw), opt_.lockstep)) {
      for (RobotIo* io : due) {
        io->frame_sent_ns = stamp_ns;
        ++(io->window.width() > 0 ? frames_windowed_ : frames_whole_);
        if (opt_.lockstep && world_.alive(io->id)) io->pans_due.push_back(stamp_ns);
      }
    } else {
      ++frames_dropped_;
    }
  }
  if (camera_tick) ++frame_seq_;
  rosgraph_msgs::msg::dds_::Clock_ clock;
  clock.clock(stamp);
  clock_.write(clock);
}

void WorldApp::applyCommand(RobotIo& io, const geometry_msgs::msg::dds_::TwistStamped_& cmd) {
  const double v = cmd.twist().linear().x(), w = cmd.twist().angular().z();
  if (!std::isfinite(v) || !std::isfinite(w))
    log("world: robot" + std::to_string(io.id) + " sent a non-finite cmd_vel; braking");
  world_.setCommand(io.id, v, w);
  io.last_command = Clock::now();
  ++io.commands;
}

void WorldApp::takePanAnswers(RobotIo& io) {
  while (auto m = io.pan_cmd.take()) {
    const std::int64_t s = dds::toNanoseconds(m->stamp());
    io.answered(s);
    if (!io.pans_due.empty() && s >= io.pans_due.front()) io.pan_answers[s] = *m;
  }
}

void WorldApp::gatherLockstep(std::int64_t stamp_ns, bool first_tick) {
  // Every live robot must answer this tick: cmd_vel stamped now, and with
  // vision in the loop the pan command of the frame due now (the frame of
  // this tick, or camera.latency earlier), so pan is deterministic.
  // The first tick waits longer. A follower's controller creates its cmd_vel
  // writer only once its vision service's writer has matched (up to
  // dds::qos::kFirstAnswerWait), so waitForServices covers that discovery;
  // but a match seen on our side is not yet one on the peer's, and the
  // first answers come while the peers finish matching each other (under
  // load in CI, seconds). Declaring a robot dead at t = 0 for that would
  // make the run depend on discovery timing.
  const double grace_s = first_tick ? static_cast<double>(dds::qos::kFirstAnswerWait.count()) : 0.0;
  const double timeout_s = opt_.command_timeout + grace_s;
  const auto timeout = std::chrono::milliseconds(std::llround(timeout_s * 1e3));
  // Odometry and cmd_vel are best effort (dds::qos::odom): while a robot's
  // command is missing, its odometry is sent again every kResend; its
  // controller answers a repeated tick with the same command, so a lost
  // sample costs time, never a different result.
  constexpr auto kResend = std::chrono::milliseconds(50);
  for (auto& io : robots_) {
    if (!world_.alive(io->id)) {
      reviveIfBack(*io, stamp_ns);
      continue;
    }
    const auto asked = Clock::now();
    const auto deadline = asked + timeout;
    auto next_resend = asked + kResend;
    const bool need_pan = !io->pans_due.empty() && io->pans_due.front() + latency_ns_ <= stamp_ns;
    const std::int64_t pan_frame = need_pan ? io->pans_due.front() : -1;
    bool got_cmd = false, got_pan = !need_pan;
    while (!(got_cmd && got_pan) && !shutdown_.requested()) {
      takePanAnswers(*io);
      if (!got_pan) {
        if (auto it = io->pan_answers.find(pan_frame); it != io->pan_answers.end()) {
          world_.setPanCommand(io->id, it->second.command());
          io->window = clipWindow(it->second.window(), sc_.camera.width, sc_.camera.height);
          io->pan_answers.erase(io->pan_answers.begin(), std::next(it));
          io->pans_due.pop_front();
          got_pan = true;
        }
      }
      while (auto m = io->cmd.take())
        if (dds::toNanoseconds(m->header().stamp()) == stamp_ns) {
          applyCommand(*io, *m);
          got_cmd = true;
        }
      if (got_cmd && got_pan) break;
      const auto now = Clock::now();
      if (now >= deadline) {
        const std::string why =
            got_cmd ? "no pan command for the frame of t=" +
                          fmt(static_cast<double>(pan_frame) * 1e-9, 3) + " s"
                    : "no cmd_vel for t=" + fmt(static_cast<double>(stamp_ns) * 1e-9, 3) + " s";
        world_.kill(io->id, why + " within " + fmt(timeout_s, 1) + " s");
        io->pans_due.clear();  // a revived robot starts afresh
        io->pan_answers.clear();
        io->window = {};
        break;
      }
      if (!got_cmd && now >= next_resend) {
        io->odom.write(io->last_odom);
        ++odom_resends_;
        next_resend = now + kResend;
      }
      // Whichever arrives first wakes us; the other reader is polled right after.
      if (!got_cmd) {
        const auto wait = std::min<Clock::duration>(deadline - now, std::chrono::milliseconds(5));
        if (auto m = io->cmd.waitForSample(wait);
            m && dds::toNanoseconds(m->header().stamp()) == stamp_ns) {
          applyCommand(*io, *m);
          got_cmd = true;
        }
      } else {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
    }
    // A stall of a second or more is worth a line: it costs the run's
    // real-time factor and would otherwise leave no trace.
    if (const double waited = std::chrono::duration<double>(Clock::now() - asked).count();
        got_cmd && got_pan && waited >= 1.0)
      log("world: robot" + std::to_string(io->id) + " answered t=" +
          fmt(static_cast<double>(stamp_ns) * 1e-9, 3) + " s after " + fmt(waited, 1) + " s");
  }
}

void WorldApp::reviveIfBack(RobotIo& io, std::int64_t stamp_ns) {
  // Lockstep: a dead robot is not waited for; it is alive again once all of
  // its services answer recent ticks: a cmd_vel (its controller came back)
  // and, with vision, a pan command (its vision service is back too; reviving
  // on the controller alone would stall every camera tick for the timeout
  // again while the vision service stays dead).
  constexpr std::int64_t kReviveTicks = 10;
  const std::int64_t window = std::max<std::int64_t>(kReviveTicks, 2 * ticks_per_frame_) * dt_ns_;
  auto recent = [&](std::int64_t s) { return s + window >= stamp_ns && s <= stamp_ns; };
  while (auto m = io.pan_cmd.take()) {
    io.answered(dds::toNanoseconds(m->stamp()));
    if (recent(dds::toNanoseconds(m->stamp())))
      io.last_pan_answer_ns = dds::toNanoseconds(m->stamp());
  }
  const bool vision_back =
      !io.image || (io.last_pan_answer_ns >= 0 && recent(io.last_pan_answer_ns));
  while (auto m = io.cmd.take()) {
    const std::int64_t s = dds::toNanoseconds(m->header().stamp());
    if (recent(s) && vision_back) {
      world_.revive(io.id, "cmd_vel for t=" + fmt(static_cast<double>(s) * 1e-9, 3) + " s" +
                               (io.image ? " and its vision answers again" : ""));
      applyCommand(io, *m);
      break;
    }
  }
}

void WorldApp::gatherRealtime() {
  const auto timeout = std::chrono::milliseconds(std::llround(opt_.command_timeout * 1e3));
  for (auto& io : robots_) {
    if (!world_.alive(io->id)) {
      if (auto m = io->cmd.takeLatest()) {
        world_.revive(io->id, "cmd_vel again (realtime)");
        applyCommand(*io, *m);
      }
      continue;
    }
    if (auto m = io->pan_cmd.takeLatest()) {
      io->answered(dds::toNanoseconds(m->stamp()));
      world_.setPanCommand(io->id, m->command());
      io->window = clipWindow(m->window(), sc_.camera.width, sc_.camera.height);
    }
    if (auto m = io->cmd.takeLatest()) {
      applyCommand(*io, *m);
      trace(io->id, "apply", dds::toNanoseconds(m->header().stamp()));
    }
    if (Clock::now() - io->last_command > timeout)
      world_.kill(io->id, "no cmd_vel for " + fmt(opt_.command_timeout, 1) + " s (realtime)");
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
  for (auto& e : world_.takeEvents()) {
    log("event " + describe(e));
    events_.push_back(std::move(e));
  }
}

void WorldApp::writeStatus(const std::string& state, double rtf) {
  nlohmann::json alive = nlohmann::json::array(), dead = nlohmann::json::array();
  for (int id : world_.ids()) (world_.alive(id) ? alive : dead).push_back(id);
  nlohmann::json s{{"state", state},
                   {"t", world_.time()},
                   {"duration", sc_.time.duration},
                   {"tick", world_.tick()},
                   {"rtf", rtf},
                   {"alive", alive},
                   {"dead", dead},
                   {"events", events_.size()}};
  const fs::path dir(opt_.out_dir);
  {
    std::ofstream f(dir / "status.json.tmp");
    f << s.dump() << '\n';
  }
  fs::rename(dir / "status.json.tmp", dir / "status.json");  // readers never see half a file
}

void WorldApp::finish(bool interrupted) {
  if (frames_) frames_->waitIdle();
  csv_->flush();
  {
    std::lock_guard lock(timing_mutex_);
    if (timing_.is_open()) timing_.flush();
  }
  if (odom_resends_ > 0)
    log("world: odometry sent again " +
        (odom_resends_ == 1 ? std::string("once") : std::to_string(odom_resends_) + " times") +
        " (a robot's cmd_vel was late or lost)");
  if (frames_whole_ + frames_windowed_ > 0)
    log("world: " + std::to_string(frames_whole_ + frames_windowed_) + " frames drawn, " +
        std::to_string(frames_windowed_) + " of them in the window their vision asked for");
  if (frames_dropped_ > 0)
    log("world: " + std::to_string(frames_dropped_) +
        " camera ticks dropped: the renderer was still drawing the previous one");
  writeEventsJson((fs::path(opt_.out_dir) / "events.json").string(), events_);
  const auto errors = metrics::computeErrors(sc_, trajectory_);
  metrics::writeErrorsCsv((fs::path(opt_.out_dir) / "errors.csv").string(), trajectory_, errors);
  const auto summary = metrics::summarize(sc_, trajectory_, errors);
  nlohmann::json j = metrics::toJson(summary);
  j["measure"] = opt_.oracle ? "oracle" : "vision";
  j["mode"] = opt_.lockstep ? "lockstep" : "realtime";
  j["world_events"] = events_.size();
  if (frames_) {
    j["camera_ticks_dropped"] = frames_dropped_;  // realtime: renderer behind
    j["frames_whole"] = frames_whole_;
    j["frames_windowed"] = frames_windowed_;
  }
  if (interrupted) j["interrupted_at_s"] = world_.time();
  std::ofstream(fs::path(opt_.out_dir) / "summary.json") << j.dump(2) << '\n';
  log(metrics::formatTable(summary));
}

int WorldApp::run() {
  log("world: waiting for the robots' services ...");
  waitForServices();
  for (auto& io : robots_)
    if (io->info) io->info->write(frames_->info(io->id));
  const std::int64_t last_tick = std::llround(sc_.time.duration / sc_.time.dt);
  if (!opt_.lockstep) {
    timing_.open((fs::path(opt_.out_dir) / "timing.csv").string());
    timing_ << "robot,event,stamp_ns,mono_ns\n";
  }
  wall_start_ = Clock::now();
  auto next_progress = wall_start_;
  bool interrupted = false;
  for (std::int64_t n = 0;; ++n) {
    const std::int64_t stamp_ns = n * dt_ns_;
    recordTruth(stamp_ns);
    if (n >= last_tick) break;
    if (shutdown_.requested()) {
      interrupted = true;
      break;
    }
    const bool camera_tick = n % ticks_per_frame_ == 0;
    publishTick(stamp_ns, camera_tick);
    if (opt_.lockstep) {
      gatherLockstep(stamp_ns, n == 0);
      world_.advance();
    } else {
      // Realtime: each physics step at its own wall time, the newest commands
      // taken just before it (a command acts within 1/physics_rate of arriving).
      const std::int64_t sub_ns = dt_ns_ / world_.substeps();
      world_.advance([&](int s) {
        std::this_thread::sleep_until(wall_start_ +
                                      std::chrono::nanoseconds(n * dt_ns_ + (s + 1) * sub_ns));
        gatherRealtime();
      });
    }
    drainEvents();
    const auto now = Clock::now();
    if (now >= next_progress) {
      const double wall = std::chrono::duration<double>(now - wall_start_).count();
      const double rtf = wall > 0 ? world_.time() / wall : 0.0;
      log("world: t=" + fmt(world_.time(), 2) + " s / " + fmt(sc_.time.duration, 1) +
          " s, real-time factor " + fmt(rtf, 2));
      writeStatus("running", rtf);
      next_progress = now + std::chrono::milliseconds(std::llround(opt_.progress_period * 1e3));
    }
  }
  const double wall = std::chrono::duration<double>(Clock::now() - wall_start_).count();
  const double rtf = wall > 0 ? world_.time() / wall : 0.0;
  log("world: " + std::string(interrupted ? "interrupted" : "done") + " at t=" +
      fmt(world_.time(), 2) + " s, wall " + fmt(wall, 2) + " s, real-time factor " + fmt(rtf, 2));
  finish(interrupted);
  writeStatus(interrupted ? "interrupted" : "done", rtf);
  return 0;
}

}  // namespace visform::world
