#pragma once
// The contract between a follower's control law and whatever feeds it: the
// ideal-sensing simulator (sim/ideal), or the DDS controller service fed by
// vision. Written first so both sides can be built against it.

#include <array>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "visform/control/law_config.hpp"

namespace visform::control {

// What follower k knows about one of its leaders i at a sample.
struct LeaderView {
  bool valid = false;  // false: not seen this sample (out of view, occluded, dead)
  double ell = 0.0;    // eq 5.1: distance leader axle ← follower camera
  double alpha = 0.0;  // eq 5.2: zeta − theta_i
  double theta = 0.0;  // eq 5.3: theta_i − theta_k
  // Exact extras that only ideal sensing provides; laws that need one of them
  // (PSFB: all, RSFB: rates) use an estimate when it is absent.
  std::optional<Eigen::Vector2d> rates;      // (ell_dot, alpha_dot)
  std::optional<Eigen::Vector2d> leader_u;   // leader's (v_i, omega_i)
  std::optional<Eigen::Vector2d> leader_du;  // leader's (v_i_dot, omega_i_dot)
};

struct FollowerSample {
  double t = 0.0;                    // sim time [s]
  std::array<LeaderView, 2> leaders;  // [0] = first leader; [1] = second (2lf only)
  bool fresh = true;  // leaders[] is a new measurement (false: held sample, predict only)
  double v = 0.0;     // own linear velocity (odometry)
  double w = 0.0;     // own angular velocity (odometry)
};

// Ok, or why a law's command is a safe mode's rather than the law's own.
enum class CommandStatus {
  Ok,
  LeaderLost,         // a leader not seen this sample: slowing down
  CollisionGuard,     // ell below ell_min: stopping
  TwoLeaderSingular,  // sin(delta) ~ 0 (Remark 5.1.5): slowing down
  BelowVmin,          // d = 0 below vmin (Remark 5.1.4): accelerating
  NonFiniteInput,     // a follower's sample: stopping
  NonFiniteBraking,   // a leader's odometry or pose: braking
  InternalNonFinite,  // the law computed a non-finite value: stopped
  WaypointsDone,      // a leader past its last waypoint: stopping
};
// The words of logs and events ("ok", "leader lost", ...).
std::string toString(CommandStatus status);

struct Command {
  double v = 0.0;  // velocity command [m/s], within limits, always finite
  double w = 0.0;  // [rad/s]
  double F = 0.0;  // force / torque the law asks of a dynamic plant (eq 2.1, m = J = 1);
  double T = 0.0;  // consistent with (v, w): v = v_own + F dt, w tracked by backstepping
  CommandStatus status = CommandStatus::Ok;
};

class FollowerController {
 public:
  virtual ~FollowerController() = default;
  // One control period of length dt [s]; never returns NaN or out-of-limit commands.
  virtual Command step(const FollowerSample& sample, double dt) = 0;
  // The current spec errors e = s_d − s (lf: ell [m], alpha [rad]; 2lf: ell_ik, ell_jk [m]).
  virtual Eigen::Vector2d errors() const = 0;
};

// Builds the law named by `cfg` for a follower with 1 (lf) or 2 (2lf) leaders.
std::unique_ptr<FollowerController> makeFollowerController(const LawConfig& cfg,
                                                           const RobotLimits& self,
                                                           const FollowerSpec& spec);

}  // namespace visform::control
