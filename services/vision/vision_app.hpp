#pragma once
// The vision service's application class: robot k's camera in, one
// Observations per frame out (empty when nothing is seen), and the pan command
// that keeps its leader(s) in view.

#include <sensor_msgs/msg/CameraInfoPubSubTypes.h>
#include <sensor_msgs/msg/ImagePubSubTypes.h>
#include <visform/msg/ObservationsPubSubTypes.h>
#include <visform/msg/PanPubSubTypes.h>

#include <chrono>
#include <cstdint>
#include <deque>
#include <fstream>
#include <map>
#include <optional>
#include <string>

#include "frame_check.hpp"
#include "visform/dds/dds.hpp"
#include "vision_core.hpp"

namespace visform::vision_service {

// What the service is doing, for its status topic.
enum class VisionMode {
  Waiting,    // no frame yet
  Searching,  // the last frame showed no robot
  Tracking,   // the last frame showed at least one
};
// "waiting", "searching", "tracking": the words on the status topic.
const char* toString(VisionMode mode);

struct VisionOptions {
  int robot = 0;
  bool lockstep = true;
  // Realtime: wall s a readout-window frame waits for its pan state.
  double pan_timeout = 0.5;
  // Lockstep: wall s a frame waits for its pan state, and a new process's
  // first frame for its camera_info and its answers' readers, before it is
  // answered without (unset: dds::qos::lockstepAnswerBound of the scenario's
  // world.command_timeout, never shorter than the world waits for it).
  std::optional<double> lockstep_wait;
  std::string log_path;      // if set: every observation as CSV (what this robot believed)
  bool roi = true;           // search around the last frame's leaders (RoiConfig)
};

class VisionApp {
 public:
  VisionApp(const scenario::Scenario& sc, VisionOptions options,
            dds::ShutdownSignal& shutdown);
  int run();

 private:
  void pump();  // takes what has come and answers every frame it can
  // Lockstep: whether the oldest waiting frame (stamp_ns) can be answered now.
  bool readyInLockstep(std::int64_t stamp_ns, bool have_pan);
  void takeInfo(const sensor_msgs::msg::dds_::CameraInfo_& info);
  // The world's camera state of a frame's tick.
  struct PanState {
    double angle = 0.0;
    FrameWindow window;  // whole: all zeros
  };
  // state: unset when the frame's own did not come (its window is unknown).
  void handleFrame(const sensor_msgs::msg::dds_::Image_& frame, double pan,
                   const std::optional<PanState>& state);
  void logFrame(double t, double pan, double pan_cmd,
                const std::vector<vision::RobotObservation>& seen);

  VisionOptions opt_;
  dds::ShutdownSignal& shutdown_;
  VisionCore core_;
  dds::Participant participant_;
  dds::Reader<sensor_msgs::msg::dds_::Image_PubSubType> image_;
  dds::Reader<sensor_msgs::msg::dds_::CameraInfo_PubSubType> info_;
  dds::Reader<visform::msg::PanPubSubType> pan_state_;
  dds::Writer<visform::msg::ObservationsPubSubType> observations_;
  dds::Writer<visform::msg::PanPubSubType> pan_cmd_;
  dds::StatusWriter status_;
  // Runs pump() on Fast DDS's receive threads, and on run()'s for pan
  // timeouts; its mutex, held while pump() runs, guards everything below.
  dds::Pump pump_{[this] { pump(); }};
  std::deque<sensor_msgs::msg::dds_::Image_> frames_waiting_;  // for their tick's pan state
  std::chrono::steady_clock::time_point waiting_since_;        // of frames_waiting_.front()
  std::int64_t last_stamp_ = 0;
  std::map<std::int64_t, PanState> pan_by_stamp_;  // world's pan state per tick
  double last_pan_ = 0.0;
  bool pan_states_ = false;  // any pan state came (only then can a frame be a window)
  std::uint64_t frames_ = 0, bad_frames_ = 0;
  double processing_ms_ = 0.0;  // running mean
  std::size_t last_seen_ = 0;
  bool have_info_ = false;
  bool world_seen_ = false;  // the world's camera writer was matched once
  std::optional<std::chrono::steady_clock::time_point> world_gone_since_;  // unmatched since
  double lockstep_wait_s_ = 0.0;  // VisionOptions::lockstep_wait, resolved
  std::uint64_t overdue_ = 0;     // lockstep frames answered after lockstep_wait_s_
  std::ofstream log_;
};

}  // namespace visform::vision_service
