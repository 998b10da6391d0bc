#pragma once
// The world's tick protocol, without DDS and without a clock of its own (the
// pattern of services/controller/controller_core.hpp): the World plus what
// the world process decides each control tick. Which robots it waits for,
// which cameras draw a frame and in which readout window, which pan command
// answers which frame, when a silent robot is declared dead and when a dead
// one is alive again. The world process (sim/world/app/world_app.cpp) reads
// the robots' topics into it, asks it what to publish, and passes the wall
// time in; the unit tests (tests/unit/world/test_world_core.cpp) do the same
// with times and messages of their own.
//
// Lockstep, per control tick t (stamps are exact integer nanoseconds):
//   cameraTick(t) on camera ticks -> publish pan states and frames ->
//   framesSent(t) / framesDropped() -> per robot expect(t), feed its answers
//   (onPanCommand, onCommand) and poll() until answered() or declared dead ->
//   world().advance().
// Realtime: the same camera ticks; before each physics step, feed the newest
// answers and poll() every robot (silence for command_timeout_s: dead).

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "visform/world/window.hpp"
#include "visform/world/world.hpp"

namespace visform::world {

struct ProtocolConfig {
  bool lockstep = true;
  std::int64_t dt_ns = 10'000'000;  // one control tick
  std::int64_t latency_ns = 0;      // lockstep: a frame's pan command is due this much later
  int image_width = 640, image_height = 480;  // windows are clipped to the image
  double command_timeout_s = 2.0;  // wall seconds a live robot may take to answer (lockstep)
                                   // or stay silent (realtime) before it is declared dead
  // Lockstep: the first tick allows this much more, counted once for all
  // robots together (their services may still be finishing discovery).
  double first_tick_grace_s = 0.0;
  // Lockstep: while a robot's cmd_vel is missing its odometry is sent again
  // this often (odometry and cmd_vel are best effort).
  std::chrono::milliseconds resend_period{50};
  // A camera whose vision did not answer its last frame sends the next one
  // only this much (sim time) later: a probe a restarted vision service
  // answers. Unbounded, frames pushed to a killed reader fill the world's
  // shared-memory segment until discovery drops the reader.
  std::int64_t probe_ns = 1'000'000'000;
  // Realtime: a vision service that answered a frame at most this long ago
  // (sim time) gets the next frame two camera periods after an unanswered
  // one, in its window (a frame lost on a lossy link), not only a probe.
  // Short: frames to a killed reader are what probe_ns bounds.
  std::int64_t answer_grace_ns = 500'000'000;
  // Realtime: a robot whose last command is older than this (wall s) stops
  // (zero command) until the next one comes, as a base driver's cmd_vel
  // watchdog stops it; it is declared dead only after command_timeout_s.
  double command_hold_s = 0.5;
  // Lockstep: while a restarted service of a rejoining robot has not
  // answered yet, each wait for the robot may take this much longer (wall):
  // the new process finishes discovery and reads its first input, and its
  // surviving service works through what came while the robot was dead.
  double rejoin_grace_s = 10.0;
  // Lockstep: a dead robot is alive again once its services answer a tick
  // at most this many ticks old (at least two camera periods), or the
  // newest probe (odometryDue) however late.
  std::int64_t revive_ticks = 10;
  int ticks_per_frame = 3;
};

// A robot's vision service answering the frame stamped frame_ns: the pan
// angle to command and the readout window of its next frame.
struct PanCommand {
  std::int64_t frame_ns = 0;
  double angle = 0.0;
  Window window;
};

// A robot's controller answering the tick stamped stamp_ns.
struct VelocityCommand {
  std::int64_t stamp_ns = 0;
  double v = 0.0, w = 0.0;
};

// One camera's part of a camera tick.
struct CameraShot {
  int id = 0;
  Window window;      // of its frame now; its pan state carries it (whole: all zeros)
  bool draw = false;  // a frame is drawn now
};

// What the protocol counted over the run (summary.json, world.log).
struct ProtocolCounts {
  std::int64_t frames_whole = 0;     // frames drawn whole
  std::int64_t frames_windowed = 0;  // frames drawn in their vision's readout window
  std::int64_t frames_dropped = 0;   // camera ticks skipped: the renderer was still busy
  std::int64_t odom_resends = 0;     // lockstep: odometry sent again, a command missing
};

class WorldCore {
 public:
  using WallClock = std::chrono::steady_clock;
  using WallTime = WallClock::time_point;

  // cameras: the robots whose frames are drawn (vision in the loop, and
  // leaders to look at), a subset of setup's robots.
  WorldCore(const WorldSetup& setup, ProtocolConfig config, std::vector<int> cameras);

  World& world() { return world_; }
  const World& world() const { return world_; }
  const ProtocolConfig& config() const { return config_; }
  const ProtocolCounts& counts() const { return counts_; }
  bool hasCamera(int id) const;
  bool isCameraTick(std::int64_t tick) const { return tick % config_.ticks_per_frame == 0; }

  // Every robot's services are up at `now`: silence is counted from then.
  void start(WallTime now);

  // A camera tick at stamp_ns: every camera's window and whether it draws a
  // frame (constructor's order). A live lockstep robot's camera draws every
  // frame (its vision answers each one, or the robot is declared dead);
  // otherwise a camera draws once its vision answered the last frame, two
  // camera periods after it while its vision answered within
  // answer_grace_ns (realtime: a lost frame), or probe_ns after it. A frame
  // nobody answered (beyond that grace) is followed by whole ones (a
  // restarted vision service has no region yet), and so is a dead robot's
  // in lockstep.
  std::vector<CameraShot> cameraTick(std::int64_t stamp_ns);
  // Whether robot id's odometry of stamp_ns is sent: always, but a dead
  // robot's in lockstep only every probe_ns (from its death on), like its
  // frames, so that what its surviving services get while it is dead is the
  // same on every run (they answer those samples before it rejoins); a
  // camera robot's with its probe frames (cameraTick(stamp_ns) first), so
  // that both of its services answer one tick.
  bool odometryDue(int id, std::int64_t stamp_ns);
  // The shots of cameraTick(stamp_ns) were sent to be drawn / were dropped.
  void framesSent(std::int64_t stamp_ns, const std::vector<CameraShot>& shots);
  void framesDropped() { ++counts_.frames_dropped; }

  // Lockstep: the world now waits for robot `id` to answer the tick
  // stamp_ns (`now`: when it started waiting). A dead robot is not waited
  // for (waiting() false): its answers may revive it.
  void expect(int id, std::int64_t stamp_ns, WallTime now, bool first_tick);
  bool waiting(int id) const;   // expected, alive and not answered yet
  bool answered(int id) const;  // expected and answered: its cmd_vel and the pan command due
  bool hasCommand(int id) const;  // this tick's cmd_vel came
  WallTime deadline(int id) const;

  // A pan command from robot id's vision service. Lockstep: kept until the
  // tick its frame's command is due (the frame's tick + latency), applied
  // then; realtime: applied at once.
  void onPanCommand(int id, const PanCommand& m);
  // A cmd_vel from robot id's controller, true when it was applied:
  // lockstep, the one stamped with the expected tick; realtime, any. A dead
  // robot's revives it when it answers a recent tick (lockstep: and, with a
  // camera, its vision answered a recent frame too, else every camera tick
  // would stall for the timeout again), or any (realtime).
  bool onCommand(int id, const VelocityCommand& c, WallTime now);

  // Robot id's `service` ("vision" or "controller") was started again and
  // has matched (lockstep): the robot is alive from this tick on (revived if
  // it was dead), and every wait for it gets rejoin_grace_s more until that
  // service has answered once (vision: a frame's pan command; controller: a
  // cmd_vel), so the world holds the tick for the new process instead of
  // declaring the robot dead on how fast it started. `why` goes to events.
  void rejoin(int id, const std::string& service, const std::string& why);
  // The restarted services of robot id that have not answered yet.
  std::vector<std::string> rejoining(int id) const;

  enum class Poll {
    Wait,            // keep waiting (lockstep) / nothing to do (realtime)
    ResendOdometry,  // lockstep: send the robot its odometry again
    Dead,            // declared dead now (World's events say why)
  };
  // Wall time passes for robot id: declares it dead when its answer is
  // overdue (lockstep) or it has been silent too long (realtime).
  Poll poll(int id, WallTime now);

 private:
  struct Wait {
    std::int64_t stamp_ns = 0;
    WallTime deadline;
    WallTime next_resend;
    double timeout_s = 0.0;
    std::optional<std::int64_t> pan_frame;  // the frame whose pan command is due now
    bool pan_due = false;                   // a frame's pan command was due at this tick
    bool got_cmd = false;
  };
  struct Robot {
    int id = 0;
    bool camera = false;
    WallTime last_command;
    bool held_stop = false;  // realtime: stopped for want of a fresh command
    std::int64_t tick_ns = -1;             // lockstep: the tick expected last
    std::int64_t last_pan_answer_ns = -1;  // lockstep, dead: newest recent pan command
    // Frames in flight: the newest sent and the newest its vision answered.
    std::int64_t frame_sent_ns = -1;
    std::int64_t frame_answered_ns = -1;
    // Lockstep: frames whose pan command is still to come (oldest first;
    // with latency the next frame is sent before the last one's is due),
    // and the commands received for them, by frame stamp.
    std::deque<std::int64_t> pans_due;
    std::map<std::int64_t, PanCommand> pan_answers;
    Window window;  // of its next frame: what its vision asked for last (clipped)
    std::optional<Wait> wait;
    // rejoin(): restarted services whose first answer is still to come.
    bool rejoin_vision = false, rejoin_controller = false;
    std::int64_t odom_probe_ns = -1;  // lockstep, dead: the last odometry sent
    std::int64_t frame_probe_ns = -1;  // lockstep, dead: the last camera tick that drew
    bool lastFrameUnanswered() const {
      return frame_sent_ns >= 0 && frame_answered_ns < frame_sent_ns;
    }
  };
  Robot& robot(int id);
  const Robot& robot(int id) const;
  bool recent(const Robot& r, std::int64_t stamp_ns) const;
  // A dead robot's answer that shows it alive: recent, or to its newest probe.
  bool aliveAnswer(const Robot& r, std::int64_t stamp_ns) const;
  void takeDuePan(Robot& r);
  void apply(Robot& r, const VelocityCommand& c, WallTime now);
  void declareDead(Robot& r, const std::string& why);

  World world_;
  ProtocolConfig config_;
  std::vector<Robot> robots_;  // the World's order
  std::optional<WallTime> first_deadline_;
  ProtocolCounts counts_;
};

}  // namespace visform::world
