#pragma once
// Second-order relative dynamics of the specification s used by the control
// laws (§5.1.1.1, §5.1.1.2, §5.1.2.1, §5.1.2.2), written as
//   s'' = g * input + g0 + gv1 * U + gv2 * U'
// where `input` is the follower's (v_k', omega_k) for d = 0 (eq 5.12) and
// (v_k', omega_k') for d != 0, and U / U' stack the leaders' velocities /
// accelerations ((v_i, omega_i[, v_j, omega_j]), eq 5.23). g0 holds everything
// computable from the measured state, its rates and the follower's own velocity.
//
// Corrections to the printed equations (every term is checked against finite
// differences of the plant in tests/unit/model/test_second_order.cpp):
// * eq 5.11, alpha row of g0 and of g_{v,1}: divide by ell^2, not ell.
// * eq 5.26: alpha rows of g0^1 and g0^2 divide by ell^2 (g0^1 and the jk row of
//   g0^2 print ell); the ell rows of g_{v,2} carry only cos(alpha) v_i' (the
//   printed ±1 entries belong to the alpha and theta rows).

#include <Eigen/Core>

#include "visform/model/first_order.hpp"
#include "visform/model/polar_state.hpp"

namespace visform::model {

// Leader–follower, s = (ell, alpha); U = u_i, U' = u_i'.
struct LfSecondOrder {
  Eigen::Matrix2d g = Eigen::Matrix2d::Zero();
  Eigen::Vector2d g0 = Eigen::Vector2d::Zero();
  Eigen::Matrix2d gv1 = Eigen::Matrix2d::Zero();
  Eigen::Matrix2d gv2 = Eigen::Matrix2d::Zero();

  Eigen::Vector2d accel(const Eigen::Vector2d& input, const Eigen::Vector2d& u_i,
                        const Eigen::Vector2d& du_i) const {
    return g * input + g0 + gv1 * u_i + gv2 * du_i;
  }
};

// eq 5.11 (d = 0), input (v_k', omega_k). Needs the rates ell', alpha'.
//   ell''   = −cos b v_k' − v_k sin b omega_k + v_k alpha' sin b
//             − alpha' sin a v_i + v_k sin b omega_i + cos a v_i'
//   alpha'' = sin b / ell v_k' − v_k cos b / ell omega_k
//             + v_k (ell alpha' cos b − ell' sin b) / ell^2
//             − (ell alpha' cos a − ell' sin a) / ell^2 v_i + v_k cos b / ell omega_i
//             − sin a / ell v_i' − omega_i'
LfSecondOrder lfSecondOrderD0(const LeaderFollowerState& x, const PolarRates& r, double v_k);

// eq 5.15 (d != 0), input (v_k', omega_k'); u_i eliminated through the measured
// rates (omega_i = theta' + omega_k), so gv1 = 0:
//   ell''   = −cos b v_k' − d sin b omega_k' + v_k theta' sin b − d omega_k theta' cos b
//             + ell alpha' (omega_k + alpha' + theta') + cos a v_i'
//   alpha'' = sin b / ell v_k' − d cos b / ell omega_k'
//             + [v_k theta' cos b + d omega_k theta' sin b − ell' (omega_k + 2 alpha' + theta')] / ell
//             − sin a / ell v_i' − omega_i'
// and theta'' = omega_i' − omega_k'.
LfSecondOrder lfSecondOrder(const LeaderFollowerState& x, const PolarRates& r,
                            const Eigen::Vector2d& u_k, double d);

// Two-leader–follower, rows (ell_ik, ell_jk, alpha_ik, alpha_jk); s = the first
// two rows. U = (v_i, omega_i, v_j, omega_j), U' its derivative (eq 5.23).
struct TlfSecondOrder {
  Eigen::Matrix<double, 4, 2> g = Eigen::Matrix<double, 4, 2>::Zero();
  Eigen::Vector4d g0 = Eigen::Vector4d::Zero();
  Eigen::Matrix4d gv1 = Eigen::Matrix4d::Zero();
  Eigen::Matrix4d gv2 = Eigen::Matrix4d::Zero();

  Eigen::Vector4d accel(const Eigen::Vector2d& input, const Eigen::Vector4d& U,
                        const Eigen::Vector4d& dU) const {
    return g * input + g0 + gv1 * U + gv2 * dU;
  }
  // Rows of s = (ell_ik, ell_jk).
  Eigen::Matrix2d gS() const { return g.topRows<2>(); }
  Eigen::Vector2d g0S() const { return g0.head<2>(); }
};

// eq 5.22 (d = 0), input (v_k', omega_k); each leader's rows are those of eq 5.11.
TlfSecondOrder tlfSecondOrderD0(const TwoLeaderState& x, const PolarRates& r_ik,
                                const PolarRates& r_jk, double v_k);

// eq 5.26 (d != 0), input (v_k', omega_k'); leader velocities kept in gv1:
//   ell''   = −cos b v_k' − d sin b omega_k' + (alpha' + theta')(v_k sin b − d omega_k cos b)
//             − alpha' sin a v_i + cos a v_i'
//   alpha'' = sin b / ell v_k' − d cos b / ell omega_k'
//             + v_k [ell (alpha' + theta') cos b − ell' sin b] / ell^2
//             + d omega_k [ell (alpha' + theta') sin b + ell' cos b] / ell^2
//             + (ell' sin a − ell alpha' cos a) / ell^2 v_i − sin a / ell v_i' − omega_i'
TlfSecondOrder tlfSecondOrder(const TwoLeaderState& x, const PolarRates& r_ik,
                              const PolarRates& r_jk, const Eigen::Vector2d& u_k, double d);

}  // namespace visform::model
