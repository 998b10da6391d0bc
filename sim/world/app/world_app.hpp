#pragma once
// The world process's application class (DESIGN §1, §3): owns the World, the
// DDS endpoints of every robot and the run folder, and runs the experiment in
// lockstep or in realtime.

#include <geometry_msgs/msg/TwistStampedPubSubTypes.h>
#include <nav_msgs/msg/OdometryPubSubTypes.h>
#include <rosgraph_msgs/msg/ClockPubSubTypes.h>
#include <sensor_msgs/msg/CameraInfoPubSubTypes.h>
#include <sensor_msgs/msg/ImagePubSubTypes.h>
#include <visform/msg/GroundTruthPubSubTypes.h>
#include <visform/msg/ObservationsPubSubTypes.h>
#include <visform/msg/PanPubSubTypes.h>

#include <chrono>
#include <cstdint>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "frame_pipeline.hpp"
#include "visform/dds/dds.hpp"
#include "visform/metrics/run_log.hpp"
#include "visform/scenario/scenario.hpp"
#include "visform/world/run_record.hpp"
#include "visform/world/world.hpp"

namespace visform::world {

struct WorldOptions {
  std::string out_dir;  // run folder
  bool lockstep = true;
  bool oracle = false;            // --measure oracle: exact observations, no vision service
  double command_timeout = 2.0;   // lockstep: wall seconds before a silent robot is dead
  double startup_timeout = 30.0;  // wall seconds to wait for every robot's services
  double progress_period = 1.0;   // wall seconds between progress lines / status writes
  std::string scheduling =
      "normal";  // the world's policy (core::useLockstepScheduling), for run.json
};

class WorldApp {
 public:
  WorldApp(const scenario::Scenario& sc, WorldOptions options, const dds::ShutdownSignal& shutdown);
  ~WorldApp();
  // Runs the experiment to its end (or shutdown) and writes the run folder; returns the exit code.
  int run();

 private:
  struct RobotIo;

  void log(const std::string& line);
  void waitForServices();
  void publishTick(std::int64_t stamp_ns, bool camera_tick);
  void publishObservations(RobotIo& io, std::int64_t stamp_ns,
                           const std::vector<RobotTruth>& truth);
  void recordTruth(std::int64_t stamp_ns);
  void takePanAnswers(RobotIo& io);
  void gatherLockstep(std::int64_t stamp_ns, bool first_tick);
  void gatherRealtime();
  void reviveIfBack(RobotIo& io, std::int64_t stamp_ns);
  void applyCommand(RobotIo& io, const geometry_msgs::msg::dds_::TwistStamped_& cmd);
  void drainEvents();
  void writeStatus(const std::string& state, double rtf);
  void finish(bool interrupted);

  const scenario::Scenario& sc_;
  WorldOptions opt_;
  const dds::ShutdownSignal& shutdown_;
  World world_;
  int ticks_per_frame_ = 3;
  std::int64_t dt_ns_ = 10'000'000;
  std::int64_t latency_ns_ = 0;  // lockstep: a frame's pan command is applied this much later
  std::int64_t frame_seq_ = 0;

  dds::Participant participant_;
  dds::Writer<rosgraph_msgs::msg::dds_::Clock_PubSubType> clock_;
  dds::Writer<visform::msg::GroundTruthPubSubType> ground_truth_;
  std::vector<std::unique_ptr<RobotIo>> robots_;

  std::ofstream log_file_;
  std::unique_ptr<GroundTruthCsv> csv_;
  // Realtime runs: timing.csv, when each frame was published and each command
  // taken into the physics (steady clock, shared by every process of this
  // host), so camera-to-command latency can be measured (scripts/swarm_bench).
  std::ofstream timing_;
  std::mutex timing_mutex_;  // the frame pipeline's thread traces too
  void trace(int robot, const char* event, std::int64_t stamp_ns);
  metrics::TrajectoryLog trajectory_;
  std::vector<Event> events_;
  std::chrono::steady_clock::time_point wall_start_;
  std::int64_t frames_dropped_ = 0;   // realtime camera ticks skipped: renderer still busy
  std::int64_t frames_whole_ = 0;     // frames drawn whole
  std::int64_t frames_windowed_ = 0;  // frames drawn in their vision's readout window
  std::int64_t odom_resends_ = 0;     // lockstep: odometry sent again, a command missing
  // Vision mode only. Last member: its thread publishes through robots_ and
  // traces into timing_, so it stops before they go.
  std::unique_ptr<FramePipeline> frames_;
};

}  // namespace visform::world
