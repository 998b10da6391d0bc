#pragma once
// The controller service's application class: robot k's DDS endpoints around
// ControllerCore. One cmd_vel per odometry sample (= per world control tick),
// computed on the odometry reader's receive thread (dds::Reader::onData).

#include <geometry_msgs/msg/TwistStampedPubSubTypes.h>
#include <nav_msgs/msg/OdometryPubSubTypes.h>
#include <visform/msg/ObservationsPubSubTypes.h>

#include <chrono>
#include <cstdint>
#include <deque>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "controller_core.hpp"
#include "visform/dds/dds.hpp"

namespace visform::controller_service {

struct ControllerOptions {
  int robot = 0;
  bool lockstep = true;
  // Lockstep: how long a camera tick waits for its frame's observations
  // before predicting without them [wall s]. It ends sooner when the world
  // went on without the tick's answer (a later tick's odometry came: it
  // declared the robot dead). Unset: dds::qos::lockstepAnswerBound of the
  // scenario's world.command_timeout, never shorter than the world waits.
  std::optional<double> observation_timeout;
  // Realtime: on a camera tick, wait up to this long for that frame's
  // observation before computing the tick's command, so the command already
  // uses it (the world applies the newest command at every physics step and
  // keeps the previous one meanwhile) [wall s]; unset: 0.9 control periods.
  std::optional<double> realtime_wait;
  bool verbose = false;
  // Realtime over links that delay commands: ControllerCore::setDelayedActuation.
  bool delayed_actuation = false;
  std::string trace_path;  // if set: CSV of each command and the frame it used
  // If set: CSV of the safety filter's interventions, a line when one starts
  // and when it ends (t, event, closest robot, its distance); the launcher
  // merges them into events.json and summary.json.
  std::string safety_log_path;
};

class ControllerApp {
 public:
  using Clock = std::chrono::steady_clock;
  ControllerApp(const scenario::Scenario& sc, ControllerOptions options,
                dds::ShutdownSignal& shutdown);
  int run();

 private:
  std::optional<std::vector<Seen>> frameFor(std::int64_t stamp_ns);
  void onOdometry();     // takes and answers every odometry sample that has come
  // Lockstep: whether the tick stamp_ns can be answered now (its frame's
  // observations came, it has no frame, or the world went on / waited too long).
  bool readyInLockstep(std::int64_t stamp_ns);
  void waitForVision();  // before cmd_vel exists (see there)
  void answer(const dds::OdometryMsg& odom);
  void logSafety(double t);  // a line per start and end of an intervention
  void watchWorld();  // every status period: ends the service once the world is gone

  ControllerOptions opt_;
  dds::ShutdownSignal& shutdown_;
  ControllerCore core_;
  std::int64_t dt_ns_;
  int ticks_per_frame_;
  std::int64_t latency_ns_;  // lockstep: a frame's observations are used this much later
  dds::Participant participant_;
  dds::Reader<nav_msgs::msg::dds_::Odometry_PubSubType> odom_;
  dds::Reader<visform::msg::ObservationsPubSubType> observations_;
  // Created by run() once a follower's vision service is matched: the
  // world's start-up check waits for this writer (waitForVision says why).
  std::optional<dds::Writer<geometry_msgs::msg::dds_::TwistStamped_PubSubType>> cmd_;
  dds::StatusWriter status_;
  std::vector<visform::msg::Observations> pending_;  // observations not yet used (realtime / early)
  std::optional<std::int64_t> used_frame_ns_;   // stamp of the frame frameFor() returned
  double used_frame_pan_ = 0.0;                 // and its camera's pan [rad] (NaN: exact observations)
  std::optional<std::int64_t> newest_seen_ns_;  // stamp of the newest observations received
  std::optional<geometry_msgs::msg::dds_::TwistStamped_> last_cmd_;  // answer to a repeated tick
  std::ofstream trace_;
  std::ofstream safety_log_;
  bool safety_active_ = false;  // an intervention under way (safety_log_)
  // Runs onOdometry on the odometry reader's receive thread (and once on
  // run()'s); its mutex, held meanwhile, guards everything below and above
  // that run() uses too.
  dds::Pump pump_{[this] { onOdometry(); }};
  std::optional<std::int64_t> last_stamp_;  // of the newest odometry answered
  // Lockstep: odometry taken, not answered yet (the oldest waits for its
  // frame's observations; a later tick behind it means the world went on).
  std::deque<dds::OdometryMsg> inbox_;
  Clock::time_point held_since_;  // when inbox_.front() began to wait
  double observation_wait_s_ = 0.0;  // ControllerOptions::observation_timeout, resolved
  std::uint64_t overdue_ = 0;        // ticks answered after observation_wait_s_ without their frame
  bool world_seen_ = false;          // the world's odometry writer was matched once
  std::optional<Clock::time_point> world_gone_since_;  // unmatched since
  std::string last_status_ = "ok";          // ControllerCore::statusText()
  Mode last_mode_ = Mode::Leader;
  std::optional<int> last_fallback_;  // the fallback leader of the last mode line
};

}  // namespace visform::controller_service
