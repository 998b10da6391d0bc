#include "visform/model/first_order.hpp"

#include <cmath>

namespace visform::model {

Matrix32d followerMatrix(const LeaderFollowerState& x, double d) {
  const double cb = std::cos(x.beta), sb = std::sin(x.beta);
  Matrix32d g;
  g << -cb, -d * sb,             // eq 5.6 row ell
      sb / x.ell, -d * cb / x.ell,  // row alpha
      0.0, -1.0;                  // row theta
  return g;
}

Matrix32d leaderMatrix(const LeaderFollowerState& x) {
  Matrix32d g;
  g << std::cos(x.alpha), 0.0,  // eq 5.6 g_i
      -std::sin(x.alpha) / x.ell, -1.0,
      0.0, 1.0;
  return g;
}

PolarRates polarRates(const LeaderFollowerState& x, const Eigen::Vector2d& u_k,
                      const Eigen::Vector2d& u_i, double d) {
  const Eigen::Vector3d r = followerMatrix(x, d) * u_k + leaderMatrix(x) * u_i;
  return {r(0), r(1), r(2)};
}

Eigen::Matrix2d lfInputTransform(double ell, double beta, double c) {
  const double cb = std::cos(beta), sb = std::sin(beta);
  Eigen::Matrix2d t;
  t << -cb, ell * sb,  // eq 5.7 / 5.13 / 5.16
      -sb / c, -ell * cb / c;
  return t;
}

Eigen::Matrix2d tlfInputTransform(double beta_ik, double beta_jk, double c) {
  const double sd = std::sin(beta_jk - beta_ik);  // sin(delta_k), eq 5.20
  Eigen::Matrix2d t;
  t << -std::sin(beta_jk), std::sin(beta_ik),  // eq 5.20 / 5.24 / 5.27
      std::cos(beta_jk) / c, -std::cos(beta_ik) / c;
  return t / sd;
}

Eigen::Vector2d leaderVelocity(const LeaderFollowerState& x, const PolarRates& r,
                               const Eigen::Vector2d& u_k, double d) {
  const double cb = std::cos(x.beta), sb = std::sin(x.beta);
  const double omega_i = r.theta_dot + u_k(1);
  const double vc = r.ell_dot + u_k(0) * cb + d * u_k(1) * sb;
  const double vs = u_k(0) * sb - d * u_k(1) * cb - x.ell * (r.alpha_dot + omega_i);
  return {vc * std::cos(x.alpha) + vs * std::sin(x.alpha), omega_i};
}

}  // namespace visform::model
