#pragma once
// The pure part of robot k's vision service: one camera frame in, the robots
// it shows out (libs/vision: detect → joint pose per robot → ell, alpha,
// theta, eq 4.1–4.4), and the pan controller of §2.1 that keeps the robot's
// leader(s) in view. No DDS here.

#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "visform/scenario/scenario.hpp"
#include "visform/vision/detector.hpp"
#include "visform/vision/observation.hpp"

namespace visform::vision_service {

struct PanConfig {
  double gain = 0.8;         // theta_p command = theta_p + gain · theta_t (bearing of the target)
  double limit = 2.5;        // |theta_p command| ≤ limit [rad]
  int hold_frames = 30;      // target unseen this many frames (after it was seen): search
  double sweep_step = 0.06;  // [rad per frame] while searching (world's pan rate limit: 3 rad/s)
  double sweep_limit = 1.5;  // searching sweeps theta_p over [-sweep_limit, sweep_limit]
  // Two leaders, one in view (this many frames): look around it for the other
  // by holding the seen one near either edge of the image in turn.
  int look_frames = 20;       // frames per side
  double edge_margin = 0.12;  // [rad] kept between the seen leader and the image edge
};

// Where the next frame is searched. Threshold and contours take about half
// of a frame's detection time, and a follower's leaders fill a part of its
// view, so after a frame that showed every leader the next is searched only
// around them (vision::Detector::detect with a region): the leaders' box,
// widened by a margin and by the pan's turn between the two frames. A
// leader missing from the region gets the whole frame searched at once (the
// same frame: no observation is lost), and so does every `full_every`-th
// frame, which finds robots that came into view elsewhere.
struct RoiConfig {
  bool enabled = true;
  int full_every = 8;      // frames
  double margin_x = 0.35;  // of the box's width, each side
  double margin_y = 0.25;  // of the box's height, each side
  int min_margin_px = 32;
};

class VisionCore {
 public:
  VisionCore(const scenario::Scenario& sc, int robot, PanConfig pan = {}, RoiConfig roi = {});

  // Every other robot seen in `image` (mono8 or rgb8) taken with pan angle `pan`.
  std::vector<vision::RobotObservation> process(const cv::Mat& image, double pan);
  // The pan angle to command after the last process() (§2.1 pan controller):
  // toward the bearing of the leader, or of the middle of both leaders.
  // While no leader is in view (from the start, or lost for hold_frames) it
  // sweeps the pan joint back and forth to find one: a leader outside the
  // field of view is still "kept looking for".
  double panCommand(double pan);

  // Frames searched whole so far (the rest only in a region).
  long wholeFrames() const { return whole_frames_; }

  void setIntrinsics(const Eigen::Matrix3d& K) { camera_.K = K; }
  const vision::CameraModel& camera() const { return camera_; }
  const std::vector<int>& leaders() const { return leaders_; }

 private:
  // The frame's detections: in the region around the last frame's leaders
  // when RoiConfig allows, else (or when one is missing there) the whole frame.
  const vision::Detections& detect(const cv::Mat& image, double pan);

  int robot_;
  std::vector<int> leaders_;  // targets of the pan: leaders (and a declared fallback)
  vision::CameraModel camera_;
  vision::Detector detector_;
  vision::RobotObserver observer_;
  PanConfig pan_;
  RoiConfig roi_config_;
  std::optional<cv::Rect> leader_box_;  // every leader's markers in the last frame
  std::optional<double> last_pan_;      // the last frame's pan
  int since_whole_ = 0;                 // frames since the last whole one
  long whole_frames_ = 0;
  std::optional<double> target_bearing_;  // theta_t of the pan target in the last frame
  double half_fov_ = 0.5;                 // [rad]
  int partial_frames_ = 0;                // frames with one of two leaders in view
  bool ever_seen_ = false;
  double sweep_dir_ = 1.0;
  std::optional<double> last_sweep_cmd_;  // the previous frame's command, while sweeping
  int unseen_frames_ = 0;
};

}  // namespace visform::vision_service
