#pragma once
// Rotations as exponential maps (§4.3.1, eq 4.21–4.23): a rotation vector
// w = theta * omega (unit axis omega, angle theta) and R = exp([w]x).

#include <Eigen/Core>
#include <array>

namespace visform::vision {

// [w]x, the skew-symmetric matrix of eq 4.22 (printed with a typo in row 3:
// the correct row is [-w_y, w_x, 0]).
Eigen::Matrix3d skew(const Eigen::Vector3d& w);

// Rodrigues' formula, eq 4.23: R = I + c1 [w]x + c2 [w]x^2 with the unit axis
// folded into w (c1 = sin(theta)/theta, c2 = (1 - cos(theta))/theta^2).
Eigen::Matrix3d expMap(const Eigen::Vector3d& w);

// Inverse of expMap: theta = acos((tr R - 1)/2), axis from the skew part;
// robust near theta = 0 and theta = pi.
Eigen::Vector3d logMap(const Eigen::Matrix3d& R);

// dR/dw_i for i = x, y, z: the analytic derivative of the exponential map
// used by Lowe's Jacobian (§4.3.3.3). Closed form of Gallego & Yezzi,
// dR/dw_i = (w_i [w]x + [w x (I - R) e_i]x) R / theta^2, equal to the printed
// c1..c4 expansion once its typos are fixed (checked against finite
// differences in the tests); [e_i]x at theta = 0.
std::array<Eigen::Matrix3d, 3> expMapDerivatives(const Eigen::Vector3d& w);

}  // namespace visform::vision
