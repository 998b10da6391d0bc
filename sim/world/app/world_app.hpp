#pragma once
// The world process's application class (docs/architecture.md §1, §3): the DDS endpoints
// of every robot and the loop that runs the experiment in lockstep or in
// realtime. What to publish, whom to wait for and who is dead is the
// WorldCore's (visform/world/world_core.hpp); the run folder's JSON files
// are libs/metrics' (run_files.hpp).

#include <rosgraph_msgs/msg/ClockPubSubTypes.h>
#include <visform/msg/GroundTruthPubSubTypes.h>

#include <chrono>
#include <cstdint>
#include <fstream>
#include <map>
#include <optional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "fault_link.hpp"
#include "frame_pipeline.hpp"
#include "robot_io.hpp"
#include "visform/dds/dds.hpp"
#include "visform/metrics/run_files.hpp"
#include "visform/metrics/run_log.hpp"
#include "visform/scenario/scenario.hpp"
#include "visform/world/delay_line.hpp"
#include "visform/world/fault_plan.hpp"
#include "visform/world/run_record.hpp"
#include "visform/world/world_core.hpp"

namespace visform::world {

struct WorldOptions {
  std::string out_dir;  // run folder; empty: the default one (metrics::makeRunFolder)
  bool lockstep = true;
  bool oracle = false;            // --measure oracle: exact observations, no vision service
  double command_timeout = 2.0;   // wall seconds before a silent robot is dead
  double startup_timeout = 30.0;  // wall seconds to wait for every robot's services, together
  // > 0 (--startup-stall): while waiting for the services, those still
  // unmatched after this many wall seconds in which no service matched are
  // started again by the launcher (a fresh DDS identity), at most
  // kRejoinTries times each; the deadline is never less than twice this
  // after the last progress (a service matched, or a restart).
  double startup_stall = 0.0;
  // Realtime: every robot's commands are applied this long after they
  // arrived (plus seeded N(0, jitter) jitter): a link delay for hosts
  // without netem (visform/world/delay_line.hpp).
  double command_delay = 0.0;   // s
  double command_jitter = 0.0;  // s
  double progress_period = 1.0;   // wall seconds between progress lines / status writes
  std::string scheduling =
      "normal";  // the world's policy (core::useLockstepScheduling), for run.json
  // The launcher's fault pipes (read, write): --fault-fds (fault_link.hpp).
  std::optional<std::pair<int, int>> fault_fds;
};

// run()'s exit code when some robot's services never came up.
inline constexpr int kExitServicesNotUp = 1;

class WorldApp {
 public:
  WorldApp(const scenario::Scenario& sc, WorldOptions options, const dds::ShutdownSignal& shutdown);
  ~WorldApp();
  // Runs the experiment to its end (or shutdown) and writes the run folder;
  // returns the exit code: 0, or kExitServicesNotUp (the robots named on stderr).
  int run();
  const std::string& runFolder() const { return folder_.dir(); }

 private:
  void log(const std::string& line);
  std::vector<std::string> waitForServices();
  void publishTick(std::int64_t stamp_ns, bool camera_tick);
  void recordTruth(std::int64_t stamp_ns);
  void gatherLockstep(std::int64_t stamp_ns, bool first_tick);
  void gatherRealtime();
  void takePanCommands(RobotIo& io);
  bool takeCommand(RobotIo& io, const geometry_msgs::msg::dds_::TwistStamped_& cmd);
  void drainEvents();
  void writeStatus(metrics::RunState state, double rtf, const std::string& error = "");
  void finish(bool interrupted, double wall_s);
  // Faults (world_faults.cpp): what the launcher sent, then the faults due now.
  void applyFaults(std::int64_t stamp_ns);
  void fromLauncher(const nlohmann::json& m, std::int64_t stamp_ns);
  void execute(const scenario::Fault& f, std::int64_t stamp_ns);
  void processDone(const scenario::Fault& f, const nlohmann::json& ack, std::int64_t stamp_ns);
  void awaitRejoin(const scenario::Fault& f, const std::vector<int>& before, std::int64_t stamp_ns);
  // Start-up: asks the launcher to start `targets` ("robot7/controller") again,
  // those with fewer than kRejoinTries restarts in `tries`; returns how many.
  // `fresh` gets each restarted one's match totals before its restart: it
  // counts as matched only once every one of them grew (its new process).
  int restartUnmatched(const std::vector<std::string>& targets, std::map<std::string, int>& tries,
                       std::map<std::string, std::vector<int>>& fresh);
  // The restarted services of `fresh` whose new process has not yet matched
  // every endpoint, though the one it replaced (killed without a goodbye)
  // still counts until its lease runs out; the others leave `fresh`.
  std::vector<std::string> staleRestarts(std::map<std::string, std::vector<int>>& fresh);
  RobotIo* io(int id);

  const scenario::Scenario& sc_;
  WorldOptions opt_;
  const dds::ShutdownSignal& shutdown_;
  metrics::RunFolder folder_;
  WorldCore core_;
  std::int64_t frame_seq_ = 0;

  dds::Participant participant_;
  dds::Writer<rosgraph_msgs::msg::dds_::Clock_PubSubType> clock_;
  dds::Writer<visform::msg::GroundTruthPubSubType> ground_truth_;
  std::vector<std::unique_ptr<RobotIo>> robots_;
  // per robot (robots_' order), realtime with a command delay only
  std::vector<DelayLine<geometry_msgs::msg::dds_::TwistStamped_>> command_delay_;

  std::ofstream log_file_;
  std::unique_ptr<GroundTruthCsv> csv_;
  // Realtime runs: timing.csv, when each frame was published and each command
  // taken into the physics (steady clock, shared by every process of this
  // host), so camera-to-command latency can be measured (scripts/swarm_bench).
  std::ofstream timing_;
  std::mutex timing_mutex_;  // the frame pipeline's thread traces too
  void trace(int robot, const char* event, std::int64_t stamp_ns);
  metrics::TrajectoryLog trajectory_;
  std::vector<metrics::RunEvent> events_;
  FaultPlan faults_;
  FaultLink fault_link_;
  std::map<int, scenario::Fault> faults_in_flight_;  // realtime: sent, not answered yet
  std::chrono::steady_clock::time_point wall_start_;
  // Vision mode only. Last member: its thread publishes through robots_ and
  // traces into timing_, so it stops before they go.
  std::unique_ptr<FramePipeline> frames_;
};

}  // namespace visform::world
