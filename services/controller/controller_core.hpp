#pragma once
// The pure part of a robot's controller service: from the robot's own
// odometry and its vision observations to a velocity command, once per
// control tick. A formation leader (in-degree 0) tracks its reference
// trajectory (control::LeaderController on dead-reckoned odometry); a follower
// runs its law (control::makeFollowerController: PSFB, RSFB or OFB with the
// sampled-data HGO inside), corrected on each new frame and predicting in
// between (FollowerSample::fresh). PSFB needs the leader's velocities: a dual
// UKF per leader (estimation::LeaderVelocityDukf, §4.4.3) estimates them from
// the measurements and the own odometry. No DDS here.

#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "visform/control/follower.hpp"
#include "visform/control/leader.hpp"
#include "visform/control/safety_filter.hpp"
#include "visform/estimation/leader_velocity_dukf.hpp"
#include "visform/formation/shape.hpp"
#include "visform/scenario/scenario.hpp"

namespace visform::controller_service {

// What a robot's controller is doing.
enum class Mode {
  Leader,      // a formation leader: its reference trajectory
  Lf,          // a follower of one leader, in view
  TwoLf,       // a follower of two leaders, both in view
  LfFallback,  // a two-leader follower that lost one leader (Remark 5.1.5: from
               // view, or it departed: kStoppedBelow) or sees both in one line
               // of sight (kSingularClear), or a
               // follower whose leader is lost but its declared fallback is in
               // view: lf on that one, at its designed place
  Acquiring,   // a two-leader follower that has not yet seen one of its leaders:
               // it slows down and looks (kAcquireTimeout)
  Stopped,     // a follower with no leader in view: slowing down to a stop
  Turning,     // stopped, and turning in place toward a leader lost behind it
};
// "leader", "lf", "2lf", "lf-fallback", "acquiring", "stopped", "turning":
// the words of the status topic and the logs.
const char* toString(Mode mode);

// Why a tick's command is what it is, beyond the mode.
struct TickStatus {
  control::CommandStatus law = control::CommandStatus::Ok;  // the law that ran
  std::optional<int> fallback_leader;  // Mode::LfFallback: the robot followed
  bool clamped = false;   // the law's command exceeded the robot's limits
  bool replaced = false;  // it was not finite: replaced by a stop
  bool safety = false;    // the safety filter changed the command
  bool operator==(const TickStatus&) const = default;
};
// The tick's status in words: "ok", the law's status ("leader lost"), the
// mode's ("looking for both leaders", "turning toward the leader lost
// behind", "fallback to robot2[: <law's status>]"), " (clamped)" and
// " (safety)" appended.
std::string toString(Mode mode, const TickStatus& status);

// One robot seen in one frame (from visform::msg::RobotObservation).
struct Seen {
  int id = 0;
  double ell = 0.0, alpha = 0.0, theta = 0.0;
};

class ControllerCore {
 public:
  ControllerCore(const scenario::Scenario& sc, int robot);

  // One control tick at sim time t [s] with own odometry (v, w). `frame` is
  // the frame taken at this tick (nullopt: no new frame, predict only), `pan`
  // the camera's pan in it (NaN: not known, the world's exact observations).
  control::Command step(double t, double v, double w,
                        const std::optional<std::vector<Seen>>& frame,
                        double pan = std::numeric_limits<double>::quiet_NaN());

  // A controller started mid-run (a restart) takes its pose from the world's
  // odometry (`odom_pose` in robot<k>/odom, whose origin is the start pose)
  // instead of the start pose; a waypoint leader goes on with its current leg.
  void resume(const core::Pose2& odom_pose);

  bool isLeader() const { return leader_ != nullptr; }
  // It takes camera frames: a follower, or a formation leader with safety.leaders.
  bool hasCamera() const { return !leader_ || safety_.has_value(); }
  Mode mode() const { return mode_; }
  // Of the last step().
  const TickStatus& status() const { return status_; }
  std::string statusText() const { return toString(mode_, status_); }
  // Commands that had to be clamped or replaced (NaN) so far.
  int corrections() const { return corrections_; }
  const core::Pose2& deadReckoned() const { return pose_; }
  // Mode::LfFallback: the leader followed and the place taken relative to it
  // (ell [m] from the own camera point d ahead, alpha [rad]; eq 5.1, 5.2).
  std::optional<int> fallbackLeader() const { return fallback_leader_; }
  const control::FollowerSpec& fallbackPlace() const { return fallback_place_; }
  double cameraOffset() const { return robot_.limits.d; }  // d [m]
  // The safety filter's part in the last step() (a follower's; a formation
  // leader has no camera and no filter).
  const control::SafetyOutcome& safety() const { return safety_outcome_; }
  // Delayed actuation (realtime over a link that delays commands): a
  // follower's law integrates its force on the last command it sent
  // (v = v_cmd + F dt) instead of on odometry's velocity, which lags the
  // commands still on their way; with 20 +- 5 ms of delay the demo's
  // followers never settled on odometry's (docs/multihost.md). Dead
  // reckoning stays on odometry. Off by default (lockstep results unchanged).
  void setDelayedActuation(bool on) { delayed_actuation_ = on; }

 private:
  bool delayed_actuation_ = false;
  double sent_v_ = 0.0, sent_w_ = 0.0;  // the last command step() returned
  control::Command followerStep(double t, double v, double w,
                                const std::optional<std::vector<Seen>>& frame);
  control::Command sanitize(control::Command c);

  const scenario::RobotConfig& robot_;
  double dt_;
  std::unique_ptr<control::LeaderController> leader_;
  std::unique_ptr<control::FollowerController> law_;       // the scenario's spec
  std::unique_ptr<control::FollowerController> fallback_;  // 2lf lost one leader: lf on the other
  struct Track {
    control::LeaderView view;   // from the last frame (valid = seen in it)
    std::optional<double> last_seen;  // [s]; unset: never seen
    double last_beta = 0.0;     // eq 5.4 bearing beta = alpha + theta when last seen [rad]
    double heading_seen = 0.0;  // own dead-reckoned heading then [rad]
    std::unique_ptr<estimation::LeaderVelocityDukf> dukf;  // PSFB only
    // Where the leader was, in the follower's dead-reckoned frame, over the
    // last kMotionWindow (from its own pose and the observations), and
    // whether it has left the formation's motion (kStoppedBelow).
    std::deque<std::pair<double, Eigen::Vector2d>> path;
    bool departed = false;
  };
  bool visible(int id, double t) const;
  // In view and not departed: a leader the follower may follow.
  bool usable(int id, double t) const { return visible(id, t) && !tracks_.at(id).departed; }
  // Its speed over the last kMotionWindow [m/s]; unset without such a history.
  std::optional<double> speedOf(const Track& tr) const;
  void updateDeparted();

  std::vector<int> leaders_;                    // i (and j) of the spec
  std::optional<int> declared_fallback_;        // formation::Spec::fallback
  std::optional<int> fallback_leader_;          // the robot fallback_ follows
  control::FollowerSpec fallback_place_;        // fallback_'s spec
  std::map<int, Track> tracks_;                 // leaders and the declared fallback
  std::map<int, formation::ShapePoint> shape_;  // the designed formation (fallback places)
  bool needs_leader_velocity_ = false;
  // A leader lost behind: turn in place toward its last bearing, at most
  // a full turn per loss (kTurnToLook*).
  std::optional<control::Command> turnToLook(double t, double v, const control::Command& law);
  double turned_ = 0.0;  // [rad] turned in place since every leader was last seen
  bool followed_ = false;  // some robot's spec names this one (leader or fallback)
  bool singular_ = false;  // 2lf: its leaders in one line of sight (kSingularClear)
  double sweep_ = 0.0;  // turning round one way (+1/−1) for a leader lost in front, or 0
  std::optional<double> last_frame_;  // [s] sim time of the last frame (seen anything or not)
  core::Pose2 pose_;     // dead-reckoned from odometry (leader waypoints, neighbours)
  // Between the law and the wheels: every robot the camera showed, kept for
  // safety.memory s, and the filter that keeps clear of them.
  std::optional<control::SafetyFilter> safety_;
  control::NeighbourMemory neighbours_{0.0};
  std::optional<control::BlindSpots> blind_;  // the last frame's, when its pan is known
  bool blind_ahead_ = false;   // safety.blind: all
  double blind_pan_ = 0.0;     // |pan| beyond which ahead is blind [rad] (kBlindBeyond)
  bool placed_ = false;        // it has held its place (kPlacedWithin, kPlacedFor)
  std::optional<double> near_since_;  // [s] near its place in every frame since
  bool leaders_seen_ = false;         // all its leaders were in view once
  control::SafetyOutcome safety_outcome_;
  std::map<int, Eigen::Vector2d> half_bodies_;  // every robot's, from the scenario
  Mode mode_ = Mode::Leader;
  TickStatus status_;
  int corrections_ = 0;
};

// A two-leader follower whose law found its leaders in one line of sight
// (|sin delta| < law.sin_delta_min) follows one of them (the declared
// fallback, else the nearer) at its designed place until it sees them with
// |sin delta| at least this, or twice sin_delta_min (seven.yaml designs
// 30 deg: 0.5).
inline constexpr double kSingularClear = 0.3;
// After this long without seeing a leader a two-leader follower falls back
// to its other leader [s] (≈ 10 frames at 30 ms).
inline constexpr double kLeaderLostAfter = 0.3;
// A dead robot stays in view (it brakes and stands where it stopped), so
// with vision nothing is lost from view when a leader dies. Without
// communication what the follower can tell is motion: from its own odometry
// and its observations it estimates where each leader is, and a leader that
// stood still (slower than kStoppedBelow over kMotionWindow) while its other
// leader moved on (faster than kMovingAbove) has departed from the
// formation's motion: the two-leader follower treats it as lost (Remark
// 5.1.5) until it moves faster than kMovingAbove again. A formation that
// stops as a whole departs from nothing.
inline constexpr double kMotionWindow = 1.0;  // [s]
inline constexpr double kStoppedBelow = 0.1;  // [m/s]
inline constexpr double kMovingAbove = 0.3;   // [m/s]
// A two-leader follower that has never seen one of its leaders slows down and
// keeps looking (its vision service looks around the leader it sees) for up
// to this long after the start [s], before it falls back to lf on the one it
// sees. Robots that start side by side (the §5.5 start poses) cannot see each
// other; following one leader at once would hold the follower abreast of the
// unseen one and in its way.
inline constexpr double kAcquireTimeout = 5.0;
// A follower that lost every leader slows down to a stop (the law's safe
// mode) while its vision service pans to look. A leader lost behind it
// (|beta| > kTurnToLookBeyond: the pan cannot turn that far, or the leader
// went out of view on that side) stays lost while the robot stands; so once
// it has stood for kTurnToLookAfter and is slower than kTurnToLookBelow, it
// turns in place toward the leader's last bearing (less its own turn since,
// from odometry) at kTurnToLookRate (or wmax), for at most one full turn per
// loss. A leader lost in front is looked for by the pan; after
// kLookAroundAfter with frames still coming (one within kLookAroundFrames) a
// robot that no other follows turns one way round for it.
inline constexpr double kTurnToLookAfter = 1.0;   // [s] since the last leader was seen
inline constexpr double kTurnToLookBeyond = 1.5;  // [rad]
inline constexpr double kTurnToLookBelow = 0.05;  // [m/s]
inline constexpr double kTurnToLookRate = 2.0;    // [rad/s]
inline constexpr double kLookAroundAfter = 5.0;   // [s] since the last leader was seen
inline constexpr double kLookAroundFrames = 1.0;  // [s]
// Forward motion is blind to the safety filter (control::BlindSpots) while
// the camera looks further off the heading than the formation has it look:
// the heading kBlindBeyond outside the image (the bench's wedge, leaders 30°
// off), or the follower's designed leader bearings plus kBlindMargin
// (seven.yaml's robot 2 has its leader 48° off by design and looks 54-61° off
// on the circle). It applies once the follower has held its place (within
// kPlacedWithin of its spec in every frame for kPlacedFor, or within
// kStartedWithin at the first sight of its leaders: a formation that starts
// formed, as the bench's wedge): one that held its place and now looks at a
// leader beside or behind it is in a formation that broke up, and where one
// does robots are everywhere. Before, it is on its way from the scenario's
// start pose, which the scenario's author laid out (§5.5: beside its leader,
// 90° off, with an empty path ahead). A follower that weaves about its place,
// as over a link that delays its commands (swarm_netfaults' demo: its pan
// swings 0.5-1.5 rad), has not held it.
inline constexpr double kBlindBeyond = 0.5236;  // [rad]
inline constexpr double kPlacedWithin = 0.15;   // [m] on ell, [rad] on alpha
inline constexpr double kPlacedFor = 2.0;       // [s]
inline constexpr double kStartedWithin = 0.05;  // [m], [rad]
inline constexpr double kBlindMargin = 0.35;    // [rad]

}  // namespace visform::controller_service
