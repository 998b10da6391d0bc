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

// Where the next frame is searched, and read out. A follower's leaders fill
// a part of its view, so after a frame that showed every leader the next is
// looked at only around them: the leaders' box, widened by a margin and by
// the pan's turn between the two frames. VisionCore::window() asks the camera
// to read out only that region (the world then draws only its pixels, most
// of a frame's cost, and sends a frame a fraction of the size). A camera that
// sends the whole frame all the same gets it searched in the region only
// (threshold and contours are about half of detection), and a leader missing
// from that region gets the whole frame searched at once. A leader missing
// from a read-out window is lost for that frame, and the next is whole. Every
// `full_every`-th frame is whole and searched whole: it finds robots that
// came into view elsewhere.
struct RoiConfig {
  bool enabled = true;
  int full_every = 8;      // frames
  double margin_x = 0.35;  // of the box's width, each side
  double margin_y = 0.25;  // of the box's height, each side
  int min_margin_px = 32;
  // Robots seen within this distance [m] are in the window too (the
  // scenario's safety.window; the safety filter's neighbours close by).
  double near_range = 0.0;
};

class VisionCore {
 public:
  VisionCore(const scenario::Scenario& sc, int robot, PanConfig pan = {}, RoiConfig roi = {});

  // Every other robot seen in `image` (mono8 or rgb8) taken with pan angle
  // `pan`. `window`: where `image` lies in the camera's whole frame, when the
  // camera read out only a window (an image of the window's size); unset:
  // `image` is the whole frame.
  std::vector<vision::RobotObservation> process(const cv::Mat& image, double pan,
                                                const std::optional<cv::Rect>& window = {});
  // The pan angle to command after the last process() (§2.1 pan controller):
  // toward the bearing of the leader, or of the middle of both leaders.
  // While no leader is in view (from the start, or lost for hold_frames) it
  // sweeps the pan joint back and forth to find one: a leader outside the
  // field of view is still "kept looking for". A robot without leaders (a
  // formation leader with safety.leaders) turns its camera straight ahead.
  double panCommand(double pan);

  // The readout window to ask the camera for, for the frame after the last
  // process() whose pan command is `pan_command`: around the leaders, in the
  // whole frame's pixels (clipped to it); unset: the whole frame.
  std::optional<cv::Rect> window(double pan_command) const;

  // Frames searched whole so far (the rest only in a region or a window).
  long wholeFrames() const { return whole_frames_; }
  // Frames that came as a readout window.
  long windowFrames() const { return window_frames_; }

  // The camera's whole frame (the scenario's camera resolution).
  cv::Size fullFrame() const { return full_; }
  void setIntrinsics(const Eigen::Matrix3d& K) { camera_.K = K; }
  const vision::CameraModel& camera() const { return camera_; }

 private:
  // The frame's detections: in the region around the last frame's leaders
  // when RoiConfig allows, else (or when one is missing there) the whole frame.
  const vision::Detections& detect(const cv::Mat& image, double pan,
                                   const std::optional<cv::Rect>& window);
  // The leaders' box widened by the margins and by a turn of the pan [rad].
  cv::Rect regionAround(const cv::Rect& box, double turn) const;

  int robot_;
  std::vector<int> leaders_;  // targets of the pan: leaders (and a declared fallback)
  vision::CameraModel camera_;
  vision::Detector detector_;
  vision::RobotObserver observer_;
  PanConfig pan_;
  RoiConfig roi_config_;
  std::optional<cv::Rect> leader_box_;  // every leader's markers in the last frame, and near_'s
  std::optional<double> last_pan_;      // the last frame's pan
  double last_turn_ = 0.0;              // |pan| change from the frame before to the last [rad]
  int since_whole_ = 0;                 // frames since the last whole one
  long whole_frames_ = 0;
  long window_frames_ = 0;
  cv::Size full_;                         // the camera's whole frame
  vision::Detections windowed_;           // a window's detections, in the whole frame's pixels
  std::optional<double> target_bearing_;  // theta_t of the pan target in the last frame
  double half_fov_ = 0.5;                 // [rad]
  int partial_frames_ = 0;                // frames with one of two leaders in view
  bool ever_seen_ = false;
  double sweep_dir_ = 1.0;
  std::vector<int> near_;  // robots seen within near_range in the last frame
  std::optional<double> last_sweep_cmd_;  // the previous frame's command, while sweeping
  int unseen_frames_ = 0;
  // Two leaders: their distance in the designed formation [m] (unset: no
  // place), whether they were once seen about that far apart, and the one
  // the pan keeps since they were seen kGapApart further apart (unset: both).
  std::optional<double> designed_gap_;
  bool gap_formed_ = false;
  std::optional<int> kept_;
};

// A two-leader follower's pan keeps only the leader ahead once its two
// leaders are seen kGapApart further apart than designed, after having been
// within kGapFormed of it (at the start robots stand anywhere) [m].
inline constexpr double kGapFormed = 0.3;
inline constexpr double kGapApart = 0.5;

}  // namespace visform::vision_service
