#pragma once
// First-order relative kinematics of a leader–follower pair (eq 5.6) and of a
// follower with two leaders (eq 5.19), and the input transformations that
// decouple them (eq 5.7, 5.13, 5.16, 5.20, 5.24, 5.27).

#include <Eigen/Core>

#include "visform/model/polar_state.hpp"

namespace visform::model {

using Matrix32d = Eigen::Matrix<double, 3, 2>;

// Time derivatives of the measured polar coordinates.
struct PolarRates {
  double ell_dot = 0.0;
  double alpha_dot = 0.0;
  double theta_dot = 0.0;  // = omega_i − omega_k
};

// eq 5.6: (ell, alpha, theta)' = g(x) u_k + g_i(x) u_i with u = (v, omega).
Matrix32d followerMatrix(const LeaderFollowerState& x, double d);  // g(x)
Matrix32d leaderMatrix(const LeaderFollowerState& x);              // g_i(x)
PolarRates polarRates(const LeaderFollowerState& x, const Eigen::Vector2d& u_k,
                      const Eigen::Vector2d& u_i, double d);

// eq 5.7 (c = d), 5.13 (c = v_k, d = 0) and 5.16 (c = d, second order): the
// follower input that produces the auxiliary input ubar on (ell, alpha):
//   [[−cos b, ell sin b], [−sin b / c, −ell cos b / c]].
// It is the inverse of the (ell, alpha) rows of the follower matrix with d → c,
// defined for c != 0 and ell > 0 (Remarks 5.1.2, 5.1.4).
Eigen::Matrix2d lfInputTransform(double ell, double beta, double c);

// eq 5.20 (c = d), 5.24 (c = v_k) and 5.27: the follower input producing ubar on
// (ell_ik, ell_jk):  (1 / sin delta) [[−sin b_jk, sin b_ik], [cos b_jk / c, −cos b_ik / c]],
// with delta = b_jk − b_ik; defined for sin delta != 0 and c != 0 (Remark 5.1.5).
Eigen::Matrix2d tlfInputTransform(double beta_ik, double beta_jk, double c);

// The leader's velocity u_i = (v_i, omega_i) recovered from the relative state,
// its rates and the follower's own velocity (eq 5.6 solved for u_i):
//   omega_i = theta' + omega_k,
//   v_i cos a = ell' + v_k cos b + d omega_k sin b,
//   v_i sin a = v_k sin b − d omega_k cos b − ell (alpha' + omega_i).
Eigen::Vector2d leaderVelocity(const LeaderFollowerState& x, const PolarRates& r,
                               const Eigen::Vector2d& u_k, double d);

}  // namespace visform::model
