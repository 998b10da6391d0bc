#include <cmath>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "visform/control/formation_law.hpp"

using namespace visform::control;

TEST(FormationLaw, RobustTermSignAndTanh) {
  LawConfig cfg;
  cfg.beta1 = 5;
  cfg.beta2 = 3;
  cfg.eps0 = 0.2;
  cfg.robust_switch = RobustSwitch::Sign;  // eq 5.41
  Eigen::Vector2d r = robustTerm(cfg, {0.01, -2.0});
  EXPECT_DOUBLE_EQ(r(0), 5.0);
  EXPECT_DOUBLE_EQ(r(1), -3.0);
  EXPECT_DOUBLE_EQ(robustTerm(cfg, {0.0, 0.0}).norm(), 0.0);  // sign(0) = 0
  cfg.robust_switch = RobustSwitch::Tanh;  // eq 5.43
  r = robustTerm(cfg, {0.1, -0.1});
  EXPECT_NEAR(r(0), 5 * std::tanh(0.5), 1e-15);
  EXPECT_NEAR(r(1), -3 * std::tanh(0.5), 1e-15);
}

TEST(FormationLaw, LyapunovColumnSolvesLyapunovEquation) {
  for (double k : {0.5, 1.0, 5.0, 12.0}) {
    Eigen::Matrix2d A;
    A << 0, 1, -k * k, -2 * k;
    // vec(P A + A^T P) = (A^T ⊗ I + I ⊗ A^T) vec(P) = −vec(I)
    Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) {
        M.block<2, 2>(2 * i, 2 * j) += A(j, i) * Eigen::Matrix2d::Identity();
        if (i == j) M.block<2, 2>(2 * i, 2 * j) += A.transpose();
      }
    const Eigen::Vector4d p = M.lu().solve(-Eigen::Vector4d(1, 0, 0, 1));
    const Eigen::Vector2d col = lyapunovColumn(k);
    EXPECT_NEAR(col(0), p(1), 1e-12) << "k = " << k;  // p12
    EXPECT_NEAR(col(1), p(3), 1e-12) << "k = " << k;  // p22
  }
}

// PSFB (eq 5.38) on the error system e'' = −g0bar − gvbar V − ubar (eq 5.32,
// s_d constant) gives the critically damped e'' + 2K e' + K^2 e = 0 (eq 5.39).
TEST(FormationLaw, PsfbGivesCriticallyDampedError) {
  LawConfig cfg;
  cfg.kind = LawKind::Psfb;
  cfg.k1 = 5;
  cfg.k2 = 2;
  Eigen::Vector2d e(0.5, -0.3), ed(0, 0);
  const Eigen::Vector2d g0(0.7, -1.1), gv_v(-0.4, 2.0);
  const double dt = 1e-4;
  for (int n = 0; n < 10000; ++n) {  // 1 s, semi-implicit Euler
    ErrorSystem es{e, ed, g0, gv_v};
    const Eigen::Vector2d u = auxiliaryInput(cfg, es);
    ed += dt * (-g0 - gv_v - u);
    e += dt * ed;
  }
  // e(t) = e0 (1 + k t) exp(−k t) at t = 1
  EXPECT_NEAR(e(0), 0.5 * (1 + 5) * std::exp(-5.0), 1e-3);
  EXPECT_NEAR(e(1), -0.3 * (1 + 2) * std::exp(-2.0), 1e-3);
}

// RSFB (eq 5.40, tanh 5.43) rejects an unknown bounded perturbation gvbar V to a
// small neighbourhood; without the robust term the offset is larger.
TEST(FormationLaw, RsfbShrinksOffsetOfUnknownPerturbation) {
  auto offset = [](double beta) {
    LawConfig cfg;
    cfg.kind = LawKind::Rsfb;
    cfg.beta1 = cfg.beta2 = beta;
    cfg.eps0 = 0.05;
    Eigen::Vector2d e(0.2, 0.2), ed(0, 0);
    const Eigen::Vector2d pert(1.0, -0.5);  // unknown g_v V
    for (int n = 0; n < 50000; ++n) {
      ErrorSystem es{e, ed, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
      ed += 1e-4 * (-pert - auxiliaryInput(cfg, es));
      e += 1e-4 * ed;
    }
    return e;
  };
  const Eigen::Vector2d e0 = offset(0.0), e5 = offset(5.0);
  EXPECT_NEAR(e0(0), -1.0 / 25, 1e-6);  // K^2 e = −pert
  EXPECT_NEAR(e0(1), 0.5 / 25, 1e-6);
  // K^2 e + beta tanh(e / eps0) = −pert: about pert / (25 + 100)
  EXPECT_LT(e5.norm(), 0.3 * e0.norm());
  EXPECT_LT(e5.cwiseAbs().maxCoeff(), 0.01);
}
