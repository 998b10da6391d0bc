#pragma once
// The auxiliary input ubar of the three formation laws (§5.3), common to the
// leader–follower (s = (ell, alpha)) and two-leader–follower (s = (ell_ik, ell_jk))
// cases through the error system (eq 5.32 / 5.37):
//   e'' = s_d'' − g0bar − gvbar V − ubar.
// The thesis' specs are constant (s_d' = s_d'' = 0, e' = −s'); the string
// reference (string_reference.hpp) makes the alpha spec time-varying.

#include <Eigen/Core>

#include "visform/control/law_config.hpp"

namespace visform::control {

struct ErrorSystem {
  Eigen::Vector2d e = Eigen::Vector2d::Zero();      // s_d − s (angle rows wrapped)
  Eigen::Vector2d e_dot = Eigen::Vector2d::Zero();  // s_d' − s', exact or estimated
  Eigen::Vector2d g0bar = Eigen::Vector2d::Zero();  // s rows of g0 (known drift)
  Eigen::Vector2d gv_v = Eigen::Vector2d::Zero();    // s rows of g_v V (PSFB only)
  // s_d'' (0 for a constant spec). Last, so that {e, e_dot, g0bar, gv_v} still
  // means what it says.
  Eigen::Vector2d sd_ddot = Eigen::Vector2d::Zero();
};

// eq 5.41 (sign) or eq 5.43 (tanh(e / eps0)), times beta = diag(beta1, beta2).
Eigen::Vector2d robustTerm(const LawConfig& cfg, const Eigen::Vector2d& e);

// PSFB eq 5.38:  ubar = s_d'' + 2 K e' + K^2 e − g0bar − gvbar V
// RSFB eq 5.40:  ubar = s_d'' + 2 K e' + K^2 e − g0bar + beta sw(e)   (e' exact)
// OFB  eq 5.52:  the RSFB form with e' and g0bar from the HGO estimates.
Eigen::Vector2d auxiliaryInput(const LawConfig& cfg, const ErrorSystem& es);

// Entries (p12, p22) of P solving P A + A^T P = −I for one error channel with
// A = [[0, 1], [−k^2, −2k]] (the closed loop of eq 5.39); used by the
// backstepping cross term of eq 5.54.
Eigen::Vector2d lyapunovColumn(double k);

}  // namespace visform::control
