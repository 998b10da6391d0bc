#include "vision_core.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>

#include "visform/core/angles.hpp"
#include "visform/core/error.hpp"
#include "visform/formation/shape.hpp"
#include "visform/scenario/markers.hpp"

namespace visform::vision_service {

namespace {

Eigen::Matrix3d intrinsicsOf(const scenario::CameraConfig& c) {
  // Same pinhole as the world's cameras: fx = fy = (w/2) / tan(hfov/2),
  // principal point at the image centre ((w−1)/2, (h−1)/2).
  const double f = (c.width / 2.0) / std::tan(core::deg2rad(c.hfov_deg) / 2.0);
  Eigen::Matrix3d K;
  K << f, 0, (c.width - 1) / 2.0, 0, f, (c.height - 1) / 2.0, 0, 0, 1;
  return K;
}

}  // namespace

VisionCore::VisionCore(const scenario::Scenario& sc, int robot, PanConfig pan, RoiConfig roi)
    : robot_(robot), observer_(scenario::markerGeometry(sc)), pan_(pan), roi_config_(roi) {
  const auto& r = sc.robot(robot);
  if (scenario::markerFamily(sc) != markers::Family::Visform)
    throw core::InputError(sc.path +
                           ": markers.family: the vision service reads only the visform family");
  leaders_ = sc.graph.leadersOf(robot);
  camera_.K = intrinsicsOf(sc.camera);
  camera_.d = r.limits.d;
  camera_.height = sc.camera.mount_height;
  camera_.tilt = 0.0;
  half_fov_ = core::deg2rad(sc.camera.hfov_deg) / 2.0;
  if (sc.safety.enabled) roi_config_.near_range = sc.safety.window;
  full_ = cv::Size(sc.camera.width, sc.camera.height);
  if (leaders_.size() == 2) {  // how far apart the formation places the two leaders
    std::map<int, double> offsets;
    for (const auto& x : sc.robots) offsets[x.id] = x.limits.d;
    const auto shape = formation::designedShape(sc.graph, offsets);
    const auto a = shape.find(leaders_[0]), b = shape.find(leaders_[1]);
    if (a != shape.end() && b != shape.end() && a->second.root == b->second.root)
      designed_gap_ = (a->second.axle - b->second.axle).norm();
  }
}

cv::Rect VisionCore::regionAround(const cv::Rect& b, double turn) const {
  // The pan's turn shifts the view by about f·turn px.
  const double shift = camera_.K(0, 0) * turn;
  const int mx = static_cast<int>(std::ceil(
      std::max<double>(roi_config_.min_margin_px, roi_config_.margin_x * b.width) + shift));
  const int my = static_cast<int>(
      std::ceil(std::max<double>(roi_config_.min_margin_px, roi_config_.margin_y * b.height)));
  return {b.x - mx, b.y - my, b.width + 2 * mx, b.height + 2 * my};
}

std::optional<cv::Rect> VisionCore::window(double pan_command) const {
  if (!roi_config_.enabled || !leader_box_ || !last_pan_ ||
      since_whole_ + 1 >= roi_config_.full_every)
    return std::nullopt;
  // The next frame's pan: toward the command (the joint's rate limit may
  // leave it short of it); with camera latency the turn under way goes on.
  const double turn = std::max(std::abs(pan_command - *last_pan_), last_turn_);
  const cv::Rect w = regionAround(*leader_box_, turn) & cv::Rect(cv::Point(), full_);
  if (w.empty()) return std::nullopt;
  return w;
}

const vision::Detections& VisionCore::detect(const cv::Mat& image, double pan,
                                             const std::optional<cv::Rect>& window) {
  const auto seesEveryLeader = [this](const vision::Detections& d) {
    return std::all_of(leaders_.begin(), leaders_.end(), [&](int id) {
      return std::any_of(d.markers.begin(), d.markers.end(),
                         [&](const vision::Detection& m) { return m.robot == id; });
    });
  };
  const vision::Detections* det = nullptr;
  const double turn = last_pan_ ? std::abs(pan - *last_pan_) : 0.0;
  if (window) {
    // All the camera read out is the window: search it all, and give the
    // corners in the whole frame's pixels (the pose uses the whole frame's K).
    windowed_ = detector_.detect(image);
    const cv::Point2f shift(static_cast<float>(window->x), static_cast<float>(window->y));
    for (vision::Detection& m : windowed_.markers)
      for (cv::Point2f& c : m.corners) c += shift;
    det = &windowed_;
    ++since_whole_;
    ++window_frames_;
  } else if (roi_config_.enabled && leader_box_ && last_pan_ &&
             since_whole_ + 1 < roi_config_.full_every) {
    det = &detector_.detect(image, regionAround(*leader_box_, turn));
    if (seesEveryLeader(*det))
      ++since_whole_;
    else
      det = nullptr;  // lost one: the whole frame, now
  }
  if (!det) {
    det = &detector_.detect(image);
    since_whole_ = 0;
    ++whole_frames_;
  }
  last_turn_ = turn;
  last_pan_ = pan;
  leader_box_.reset();
  if (seesEveryLeader(*det) && !leaders_.empty()) {
    cv::Rect box;
    for (const vision::Detection& m : det->markers) {
      if (std::find(leaders_.begin(), leaders_.end(), m.robot) == leaders_.end()) continue;
      const cv::Rect r =
          cv::boundingRect(std::vector<cv::Point2f>(m.corners.begin(), m.corners.end()));
      box = box.empty() ? r : (box | r);
    }
    leader_box_ = box;
  }
  return *det;
}

std::vector<vision::RobotObservation> VisionCore::process(const cv::Mat& image, double pan,
                                                          const std::optional<cv::Rect>& window) {
  if (window &&
      (window->size() != image.size() || (*window & cv::Rect(cv::Point(), full_)) != *window))
    throw core::InputError("vision: a " + std::to_string(image.cols) + "x" +
                           std::to_string(image.rows) + " image is not the window " +
                           std::to_string(window->width) + "x" + std::to_string(window->height) +
                           " at (" + std::to_string(window->x) + ", " + std::to_string(window->y) +
                           ") of the camera's " + std::to_string(full_.width) + "x" +
                           std::to_string(full_.height) + " frame");
  const vision::Detections& det = detect(image, pan, window);
  std::vector<vision::RobotObservation> seen = observer_.observe(det, camera_, pan);
  seen.erase(
      std::remove_if(seen.begin(), seen.end(), [&](const auto& o) { return o.robot == robot_; }),
      seen.end());
  // The next window holds the robots close by as well (the safety filter's
  // neighbours), not only the leaders: a robot near stays in every frame.
  near_.clear();
  for (const auto& o : seen)
    if (o.vars.ell < roi_config_.near_range) near_.push_back(o.robot);
  if (leader_box_)
    for (const vision::Detection& m : det.markers)
      if (std::find(near_.begin(), near_.end(), m.robot) != near_.end())
        *leader_box_ |= cv::boundingRect(std::vector<cv::Point2f>(m.corners.begin(), m.corners.end()));
  // Pan target: the leaders' bearings in the camera (eq 4.2), their middle for two.
  std::vector<double> bearings;
  std::vector<const vision::RobotObservation*> views;
  for (int id : leaders_)
    for (const auto& o : seen)
      if (o.robot == id) {
        bearings.push_back(o.vars.theta_t);
        views.push_back(&o);
      }
  if (views.size() == 2 && designed_gap_) {
    // Both leaders seen, but much further apart than the formation places
    // them: one stands (a dead robot brakes and stays in view) while the
    // other moved on, and one view cannot hold both for long. Keep the one
    // ahead of the other along its own heading: the one moving on, which the
    // controller follows alone (controller_core.hpp, kStoppedBelow).
    const auto at = [](const vision::RobotObservation& o) {
      const double beta = o.vars.alpha + o.vars.theta;  // eq 5.4, in our frame
      return Eigen::Vector2d(o.vars.ell * std::cos(beta), o.vars.ell * std::sin(beta));
    };
    const Eigen::Vector2d p0 = at(*views[0]), p1 = at(*views[1]);
    const double gap = (p0 - p1).norm();
    if (gap <= *designed_gap_ + kGapFormed) {
      gap_formed_ = true;
      kept_.reset();  // together again: both are leaders
    } else if (gap_formed_ && gap > *designed_gap_ + kGapApart) {
      const auto ahead = [](const Eigen::Vector2d& p, const Eigen::Vector2d& other, double heading) {
        return (p - other).dot(Eigen::Vector2d(std::cos(heading), std::sin(heading)));
      };
      kept_ = ahead(p0, p1, views[0]->vars.theta) >= ahead(p1, p0, views[1]->vars.theta)
                  ? views[0]->robot
                  : views[1]->robot;
    }
  }
  if (kept_) {
    // Only the kept leader steers the pan, and the other is not looked for
    // around it (that would hold the kept one at an image edge): the one
    // left behind comes back into view by itself once it moves on again.
    bearings.clear();
    for (const auto* o : views)
      if (o->robot == *kept_) bearings.push_back(o->vars.theta_t);
  }
  if (bearings.empty()) {
    target_bearing_.reset();
    ++unseen_frames_;
    return seen;
  }
  double sum = 0.0;
  for (double b : bearings) sum += b;
  target_bearing_ = sum / static_cast<double>(bearings.size());
  unseen_frames_ = 0;
  ever_seen_ = true;
  // A two-leader follower that sees only one leader (at the start robots may
  // stand side by side, outside each other's field of view) looks for the
  // other around the one it sees, which stays in view all the while: its
  // controller keeps following it (lf fallback, Remark 5.1.5) meanwhile.
  partial_frames_ = leaders_.size() == 2 && bearings.size() == 1 && !kept_ ? partial_frames_ + 1 : 0;
  if (partial_frames_ > pan_.hold_frames) {
    const int phase = (partial_frames_ - pan_.hold_frames) / pan_.look_frames;
    const double side =
        phase % 2 == 0 ? 1.0 : -1.0;  // seen leader at the left, then the right edge
    *target_bearing_ -= side * std::max(0.0, half_fov_ - pan_.edge_margin);
  }
  return seen;
}

double VisionCore::panCommand(double pan) {
  // A formation leader's camera (safety.leaders) looks where the robot drives.
  if (leaders_.empty()) return std::clamp(pan - pan_.gain * pan, -pan_.limit, pan_.limit);
  double cmd = pan;
  const bool sweeping = !target_bearing_ && (!ever_seen_ || unseen_frames_ > pan_.hold_frames);
  if (target_bearing_) {
    cmd = pan + pan_.gain * *target_bearing_;
  } else if (sweeping) {
    // Search: a triangle sweep; frame-driven, so lockstep runs stay deterministic.
    // It steps on from the last sweep command, at most a step ahead of the
    // frame's pan: with camera.latency that command is not applied yet when
    // the next frame is taken, and stepping from the frame's pan swept at half
    // speed. (Without latency the joint has reached it: the same as its pan.)
    const double base = last_sweep_cmd_ ? pan + std::clamp(*last_sweep_cmd_ - pan, -pan_.sweep_step,
                                                           pan_.sweep_step)
                                        : pan;
    if (base >= pan_.sweep_limit) sweep_dir_ = -1.0;
    if (base <= -pan_.sweep_limit) sweep_dir_ = 1.0;
    cmd = base + sweep_dir_ * pan_.sweep_step;
  }
  cmd = std::clamp(cmd, -pan_.limit, pan_.limit);
  last_sweep_cmd_ = sweeping ? std::optional<double>(cmd) : std::nullopt;
  return cmd;
}

}  // namespace visform::vision_service
