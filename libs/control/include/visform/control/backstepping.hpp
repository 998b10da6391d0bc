#pragma once
// Backstepping on omega for d = 0 (§5.4). The laws give the desired
// (v_k', omega_k^d) (eq 5.53); the torque input of the dynamic plant is
//   omega_k' = omega_d' − k_z (omega_k − omega_d) + r^T g_{*,2}          (eq 5.54)
// with r = 2 B^T P z, z = (e, e') per channel and P of eq 5.39's closed loop:
// adding (omega_k − omega_d)^2 / 2 to V = z^T P z then gives
// V' = −|z|^2 − k_z (omega_k − omega_d)^2 (the "innovation" term of 5.54).
// g_{*,2} is the column of omega_k in s'' (eq 5.11 / 5.22), entering e'' as
// −g_{*,2} (omega_k − omega_d).
//
// omega_d' has no closed form (it depends on unmeasured rates), so a second
// high-gain observer fed omega_d estimates it (eq 5.55). The printed 5.55 feeds
// omega_d' into its own innovation; corrected:
//   w1' = w2 + (a1 / eps) (omega_d − w1),  w2' = (a2 / eps^2) (omega_d − w1),  omega_d' ≈ w2.
// k_z is not given in the thesis. Measured here (LawConfig defaults: extended
// observer eps 0.05, |omega| <= omega_max = 3): k_z = 10 and 30 both settle every
// §5.5 case; without the omega bound and with wmax 11.5 and T <= 20, k_z = 30
// drove one OFB (eps 0.1) case into a torque-saturated limit cycle that k_z = 10
// avoided. A colleague saw k_z = 10 cycle with eps 0.1. Default: 30.

#include <Eigen/Core>

#include "visform/control/law_config.hpp"
#include "visform/estimation/high_gain_observer.hpp"

namespace visform::control {

class Backstepping {
 public:
  explicit Backstepping(const LawConfig& cfg);

  // Forget omega_d history (after a safe mode or a reacquisition).
  void reset() { started_ = false; }

  // eq 5.54: omega_k' for the desired omega_d at this period.
  double torque(double omega_d, double omega, const Eigen::Vector2d& e,
                const Eigen::Vector2d& e_dot, const Eigen::Vector2d& g_star2, double dt);

  double omegaDDot() const { return omega_d_dot_; }  // last estimate of omega_d'

 private:
  LawConfig cfg_;
  estimation::HighGainObserver ext_;  // eq 5.55
  Eigen::Vector2d p1_, p2_;           // (p12, p22) of channels 1 and 2
  bool started_ = false;
  double omega_d_dot_ = 0.0;
};

}  // namespace visform::control
