#pragma once
// A scenario: the robots, their formation graph and laws, time, sensing and
// the world around them, as read from a YAML file (format: docs/scenario-format.md;
// README, "Scenario format"). Every program of visform takes one.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "visform/control/law_config.hpp"
#include "visform/control/leader.hpp"
#include "visform/control/safety_filter.hpp"
#include "visform/core/se2.hpp"
#include "visform/formation/graph.hpp"
#include "visform/scenario/faults.hpp"

namespace visform::scenario {

// The longest run a scenario may ask for, in control ticks (duration / dt):
// 10^9 ticks is 116 days at dt = 0.01 s, and keeps every tick's stamp in
// nanoseconds far inside 64 bits.
inline constexpr double kMaxTicks = 1e9;

struct TimeConfig {
  double dt = 0.01;          // control period [s]
  double duration = 20.0;    // [s]
  int substeps = 10;         // RK4 integration sub-steps per control period (visform-sim)
  // Period of the relative measurements fed to the followers [s]; 0 means
  // "continuous": a fresh measurement every integration sub-step (the thesis' setting).
  double measurement_period = 0.01;
  bool continuous() const { return measurement_period <= 0.0; }
};

struct MeasurementConfig {
  bool noise = false;              // add N(bias, diag(covariance)) to (ell, alpha, theta) (§4.5)
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d covariance = Eigen::Vector3d::Zero();
};

struct BodyConfig {
  // [m], box around the axle centre; wide enough to hold the default marker
  // octagon (libs/markers: apothem 0.22 m), so bodies collide before octagons overlap.
  double length = 0.50, width = 0.46, height = 0.15;
};

struct RobotConfig {
  int id = 0;
  core::Pose2 pose;
  double speed = 0.0;  // initial linear speed [m/s]
  control::RobotLimits limits;
  BodyConfig body;
  // Exactly one of the two: a formation leader follows a trajectory, a follower a spec.
  std::optional<control::TrajectoryConfig> trajectory;
  std::optional<formation::Spec> follow;
  control::LawConfig law;  // follower law (unused by a formation leader)
  int line = 0;            // line of this robot in the file, for messages

  std::string name() const { return "robot" + std::to_string(id); }
  bool isLeader() const { return trajectory.has_value(); }
};

// A follower's formation spec as its law takes it (lf: ell, alpha; 2lf: both ells).
control::FollowerSpec followerSpec(const formation::Spec& s);

struct CameraConfig {
  int width = 640, height = 480;
  double hfov_deg = 60.0;
  double mount_height = 0.28;  // [m] above the floor (= the default marker centre height)
  double period = 0.03;        // frame period of the world's cameras [s]
  // Lockstep only: a frame taken at tick t is used (its observations by the
  // controller, its pan command by the world) at tick t + latency. 0 (the
  // default, as in the thesis): at its own tick, drawing and vision on the
  // critical path of every camera tick. One period: drawing and vision of a
  // frame overlap the control ticks until the next frame. A multiple of
  // time.dt, at most `period`. Realtime runs have their real latency. [s]
  double latency = 0.0;
  bool pan = true;             // pan joint driven by the vision service
  double pan_rate = 3.0;       // pan joint rate limit [rad/s]
  bool rgb = false;            // publish rgb8 (else mono8)
  // Image effects (§4.3.2, Fig. 4.29), all off by default.
  double noise_sigma = 0.0, blur_sigma = 0.0, gain = 1.0, offset = 0.0, fog = 0.0;
};

struct MarkerConfig {
  // Defaults = libs/markers' OctagonGeometry (sized for a 640x480, 60 deg camera at 0.3-4 m).
  double face_width = 0.14, face_height = 0.196;  // [m], outer edge of the black border
  double radius = 0.22;                           // octagon apothem [m]
  double mount_height = 0.18;                     // bottom of the faces above the floor [m]
  std::string family = "visform";                  // visform | tag36h11 | aruco4x4_50 (markers::familyName)
  // Octagon sides that carry a marker (0: front, counter-clockwise): the five
  // rear ones by default; all eight let a camera see oncoming robots too.
  std::vector<int> faces = {2, 3, 4, 5, 6};
};

struct WorldConfig {
  std::string mode = "lockstep";     // lockstep | realtime
  double command_timeout = 2.0;      // lockstep: wall seconds before a robot is declared dead
  double physics_rate = 1000.0;      // [Hz]
  Eigen::Vector2d odom_noise = Eigen::Vector2d::Zero();  // std dev of (v, w) odometry
};

struct Scenario {
  std::string name;
  std::string path;  // file it was read from ("" when parsed from text)
  std::uint64_t seed = 1;
  TimeConfig time;
  MeasurementConfig measurement;
  std::vector<RobotConfig> robots;
  formation::Graph graph;
  CameraConfig camera;
  MarkerConfig markers;
  WorldConfig world;
  control::SafetyConfig safety;  // every follower's safety filter (`safety:`)
  FaultSchedule faults;  // `faults:` and `restart:` (faults.hpp)

  const RobotConfig& robot(int id) const;  // throws core::InputError for an unknown id
  std::vector<int> followers() const;      // in topological order
};

// Reads and validates a scenario. Every problem is a core::InputError whose
// message is `file:line: field: reason` (programs print it and exit with 2).
Scenario loadScenario(const std::string& path);
Scenario parseScenario(const std::string& yaml_text, const std::string& origin = "<text>");

// Control ticks per camera frame (camera.period / time.dt, at least 1). The
// world and the controller service agree on it: frame n is taken at tick
// n · ticksPerFrame.
int ticksPerFrame(const Scenario& sc);
// camera.latency in control ticks (lockstep: a frame taken at tick t is used at
// tick t + latencyTicks).
int latencyTicks(const Scenario& sc);

}  // namespace visform::scenario
