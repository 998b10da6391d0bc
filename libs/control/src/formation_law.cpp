#include "visform/control/formation_law.hpp"

#include <cmath>

namespace visform::control {

namespace {

double sign(double x) { return (x > 0.0) - (x < 0.0); }  // eq 5.41: sign(0) = 0

}  // namespace

Eigen::Vector2d robustTerm(const LawConfig& cfg, const Eigen::Vector2d& e) {
  Eigen::Vector2d sw;
  for (int i = 0; i < 2; ++i) {
    sw(i) = cfg.robust_switch == RobustSwitch::Sign ? sign(e(i)) : std::tanh(e(i) / cfg.eps0);
  }
  return {cfg.beta1 * sw(0), cfg.beta2 * sw(1)};
}

Eigen::Vector2d auxiliaryInput(const LawConfig& cfg, const ErrorSystem& es) {
  const Eigen::Vector2d k(cfg.k1, cfg.k2);
  Eigen::Vector2d ubar = es.sd_ddot + 2.0 * k.cwiseProduct(es.e_dot) +
                         k.cwiseProduct(k).cwiseProduct(es.e) - es.g0bar;
  if (cfg.kind == LawKind::Psfb) {
    ubar -= es.gv_v;  // eq 5.38
  } else {
    ubar += robustTerm(cfg, es.e);  // eq 5.40 / 5.52 with 5.41 or 5.43
  }
  return ubar;
}

Eigen::Vector2d lyapunovColumn(double k) {
  // A = [[0, 1], [−a, −b]], a = k^2, b = 2k:  p12 = 1 / (2a),  p22 = (1 + a) / (2ab).
  const double a = k * k, b = 2.0 * k;
  return {1.0 / (2.0 * a), (1.0 + a) / (2.0 * a * b)};
}

}  // namespace visform::control
