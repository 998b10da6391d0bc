#pragma once
// Plain configuration of robots' limits, formation specs and control laws, as
// read from a scenario. No behaviour here.

#include <string>
#include <vector>

namespace visform::control {

struct RobotLimits {
  double d = 0.0;      // camera offset ahead of the axle [m] (0: Scorpion, >0: TXT)
  double vmax = 1.6;   // [m/s]
  double wmax = 3.0;   // [rad/s]
  double Fmax = 10.0;  // force limit of the dynamic model [N] (m = 1)
  double Tmax = 20.0;  // torque limit [N m] (J = 1)
};

// Desired edge specification for a follower (§2.3).
struct FollowerSpec {
  int mode_leaders = 1;       // 1: leader–follower s = (ell, alpha); 2: two-leader s = (ell_ik, ell_jk)
  double ell_d = 1.0;         // lf: desired ell [m];   2lf: desired ell_ik
  double second_d = 0.0;      // lf: desired alpha [rad]; 2lf: desired ell_jk [m]
};

enum class LawKind { Psfb, Rsfb, Ofb };
enum class RobustSwitch { Tanh, Sign };

// The string-stable reference of a leader–follower spec (law option `string`,
// libs/control/string_reference.hpp derives it). Off: the thesis' rigid spec,
// alpha measured against the leader's own heading. On: alpha against a
// filtered leader heading whose time constants scale with a = |ell_d cos
// alpha_d| / v, the time the follower needs to cover the spec's lever arm.
struct StringConfig {
  bool on = false;
  double heading_lag = 1.0;  // T  = heading_lag * a: bandwidth of the heading filter
  double turn_lag = 3.0;     // Tw = turn_lag * a: of its turn-rate estimate (no lag on circles)
  double v_floor = 0.25;     // [m/s] a uses max(|v|, v_floor): a standing follower filters hardest
  double min_lag = 0.2;      // [s] lower bound on T (and Tw): a spec with no lever arm
  // Transient time headway on ell: ell_d + headway (v − vbar), vbar the own
  // speed averaged over speed_memory. 0: the thesis' constant spacing.
  double headway = 0.1;        // h [s]
  double speed_memory = 10.0;  // Tv [s]
};

struct LawConfig {
  LawKind kind = LawKind::Ofb;
  double k1 = 5.0, k2 = 5.0;        // K = diag(k1, k2)      (eq 5.38)
  double beta1 = 5.0, beta2 = 5.0;  // beta = diag(b1, b2)   (eq 5.40–5.43)
  RobustSwitch robust_switch = RobustSwitch::Tanh;
  double eps0 = 0.2;                // tanh width of eq 5.43
  // HGO epsilon (eq 3.18, 5.44). 0.1 suits camera measurements (30 ms, noisy):
  // under vision, PSFB and RSFB take their rates from it, and with 0.01 half of
  // the thesis PSFB/RSFB scenarios did not settle in deploy/swarm (rates too noisy).
  double hgo_eps = 0.1;
  std::vector<double> hgo_alpha = {2.0, 1.0};  // Hurwitz coefficients of the HGO
  double hgo_saturation = 10.0;     // bound on estimated rates (against peaking)
  bool hgo_model = true;            // feed the HGO the known part of s'' (eq 5.44's model term)
  double kz = 30.0;                 // backstepping gain on omega for d = 0 (not in the thesis)
  double vmin = 0.05;               // d = 0: |v| kept above this (Remark 5.1.4) [m/s]
  double ell_min = 0.3;             // below this the law stops (collision guard) [m]
  // Added by libs/control:
  double backstep_eps = 0.05;       // d = 0: epsilon of the extended HGO for omega_d' (eq 5.55)
  double sin_delta_min = 0.15;      // 2lf: |sin delta_k| below this is singular (Remark 5.1.5)
  double safe_decel = 1.0;          // deceleration of the safe modes (leader lost, ...) [m/s^2]
  // The law's own bound on |omega| commands (used as min(this, wmax)). With the
  // torque limit, a larger turn rate lets the saturated laws slalom: at wmax 11.5
  // the 7-robot formation of §5.5 falls into heading limit cycles; at 3 it settles.
  double omega_max = 3.0;           // [rad/s]
  StringConfig string;              // leader–follower specs only; 2lf specs hold no heading
};

}  // namespace visform::control
