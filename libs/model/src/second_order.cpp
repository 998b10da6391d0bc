#include "visform/model/second_order.hpp"

#include <cmath>

namespace visform::model {

namespace {

// eq 5.11 rows of one leader (also the leader blocks of eq 5.22).
LfSecondOrder rowsD0(const LeaderFollowerState& x, const PolarRates& r, double v_k) {
  const double ca = std::cos(x.alpha), sa = std::sin(x.alpha);
  const double cb = std::cos(x.beta), sb = std::sin(x.beta);
  const double l = x.ell, l2 = x.ell * x.ell;
  LfSecondOrder m;
  m.g << -cb, -v_k * sb,
      sb / l, -v_k * cb / l;
  m.g0 << v_k * r.alpha_dot * sb,
      v_k * (l * r.alpha_dot * cb - r.ell_dot * sb) / l2;  // printed: / ell (typo)
  m.gv1 << -r.alpha_dot * sa, v_k * sb,
      -(l * r.alpha_dot * ca - r.ell_dot * sa) / l2, v_k * cb / l;  // printed: / ell (typo)
  m.gv2 << ca, 0.0,
      -sa / l, -1.0;
  return m;
}

// eq 5.26 rows of one leader (leader velocity kept in gv1).
LfSecondOrder rowsDFull(const LeaderFollowerState& x, const PolarRates& r,
                        const Eigen::Vector2d& u_k, double d) {
  const double ca = std::cos(x.alpha), sa = std::sin(x.alpha);
  const double cb = std::cos(x.beta), sb = std::sin(x.beta);
  const double l = x.ell, l2 = x.ell * x.ell;
  const double v = u_k(0), w = u_k(1);
  const double bdot = r.alpha_dot + r.theta_dot;  // beta' = alpha' + theta'
  LfSecondOrder m;
  m.g << -cb, -d * sb,
      sb / l, -d * cb / l;
  m.g0 << bdot * (v * sb - d * w * cb),
      v * (l * bdot * cb - r.ell_dot * sb) / l2 + d * w * (l * bdot * sb + r.ell_dot * cb) / l2;
  m.gv1 << -r.alpha_dot * sa, 0.0,
      (r.ell_dot * sa - l * r.alpha_dot * ca) / l2, 0.0;
  m.gv2 << ca, 0.0,
      -sa / l, -1.0;
  return m;
}

TlfSecondOrder stack(const LfSecondOrder& a, const LfSecondOrder& b) {
  TlfSecondOrder m;
  // Row order (ell_ik, ell_jk, alpha_ik, alpha_jk); leader columns (i, i, j, j).
  m.g.row(0) = a.g.row(0);
  m.g.row(1) = b.g.row(0);
  m.g.row(2) = a.g.row(1);
  m.g.row(3) = b.g.row(1);
  m.g0 << a.g0(0), b.g0(0), a.g0(1), b.g0(1);
  m.gv1.block<1, 2>(0, 0) = a.gv1.row(0);
  m.gv1.block<1, 2>(1, 2) = b.gv1.row(0);
  m.gv1.block<1, 2>(2, 0) = a.gv1.row(1);
  m.gv1.block<1, 2>(3, 2) = b.gv1.row(1);
  m.gv2.block<1, 2>(0, 0) = a.gv2.row(0);
  m.gv2.block<1, 2>(1, 2) = b.gv2.row(0);
  m.gv2.block<1, 2>(2, 0) = a.gv2.row(1);
  m.gv2.block<1, 2>(3, 2) = b.gv2.row(1);
  return m;
}

}  // namespace

LfSecondOrder lfSecondOrderD0(const LeaderFollowerState& x, const PolarRates& r, double v_k) {
  return rowsD0(x, r, v_k);
}

LfSecondOrder lfSecondOrder(const LeaderFollowerState& x, const PolarRates& r,
                            const Eigen::Vector2d& u_k, double d) {
  const double cb = std::cos(x.beta), sb = std::sin(x.beta);
  const double sa = std::sin(x.alpha), ca = std::cos(x.alpha);
  const double l = x.ell;
  const double v = u_k(0), w = u_k(1);
  LfSecondOrder m;
  m.g << -cb, -d * sb,
      sb / l, -d * cb / l;
  m.g0 << v * r.theta_dot * sb - d * w * r.theta_dot * cb +
              l * r.alpha_dot * (w + r.alpha_dot + r.theta_dot),
      (v * r.theta_dot * cb + d * w * r.theta_dot * sb -
       r.ell_dot * (w + 2.0 * r.alpha_dot + r.theta_dot)) / l;
  m.gv2 << ca, 0.0,
      -sa / l, -1.0;
  return m;
}

TlfSecondOrder tlfSecondOrderD0(const TwoLeaderState& x, const PolarRates& r_ik,
                                const PolarRates& r_jk, double v_k) {
  return stack(rowsD0(x.ik, r_ik, v_k), rowsD0(x.jk, r_jk, v_k));
}

TlfSecondOrder tlfSecondOrder(const TwoLeaderState& x, const PolarRates& r_ik,
                              const PolarRates& r_jk, const Eigen::Vector2d& u_k, double d) {
  return stack(rowsDFull(x.ik, r_ik, u_k, d), rowsDFull(x.jk, r_jk, u_k, d));
}

}  // namespace visform::model
