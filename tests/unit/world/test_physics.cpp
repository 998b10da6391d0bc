#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "visform/core/angles.hpp"
#include "visform/core/error.hpp"
#include "visform/world/physics.hpp"

using namespace visform;
using world::BodyConfig;
using world::Physics;

namespace {

void run(Physics& p, double seconds) {
  const int n = static_cast<int>(std::lround(seconds / p.config().dt));
  for (int i = 0; i < n; ++i) p.step();
}

}  // namespace

TEST(Physics, CommandedVelocitiesGiveTheRightCircle) {
  Physics p;
  const int r = p.addRobot(BodyConfig{}, {1.0, -2.0, 0.3});  // k_v = k_w = 100
  const double v = 0.5, w = 1.0, R = v / w;
  p.setCommand(r, v, w);
  run(p, 1.0);  // transient of the drive loop (time constant 1/k = 10 ms)
  auto s = p.state(r);
  EXPECT_NEAR(s.v, v, 1e-6);
  EXPECT_NEAR(s.w, w, 1e-6);
  // Least-squares circle through 8 s of positions (> one turn of 2π s):
  // x² + y² = 2 cx x + 2 cy y + c.
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < 8000; ++i) {
    p.step();
    pts.push_back(p.state(r).pose.position());
  }
  Eigen::MatrixXd A(pts.size(), 3);
  Eigen::VectorXd b(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    A.row(static_cast<Eigen::Index>(i)) << 2 * pts[i].x(), 2 * pts[i].y(), 1.0;
    b(static_cast<Eigen::Index>(i)) = pts[i].squaredNorm();
  }
  const Eigen::Vector3d sol = A.colPivHouseholderQr().solve(b);
  const Eigen::Vector2d centre(sol(0), sol(1));
  const double radius = std::sqrt(sol(2) + centre.squaredNorm());
  EXPECT_NEAR(radius, R, 1e-6);
  double worst = 0.0;
  for (const auto& q : pts) worst = std::max(worst, std::abs((q - centre).norm() - R));
  EXPECT_LT(worst, 1e-6) << "radius error over 8 s";
  // Heading advanced by w t exactly as the unicycle (eq 2.1) says.
  BodyConfig slow;
  slow.k_v = slow.k_w = 20.0;  // T = 20 (1 − w) ≤ Tmax = 20: never saturated
  Physics q;
  q.addRobot(slow, {0, 0, 0});
  q.setCommand(0, v, w);
  run(q, 3.0);
  EXPECT_NEAR(q.state(0).pose.theta, core::wrapAngle(w * 3.0 - w / 20.0), 2e-3);  // lag 1/k_w
}

TEST(Physics, NoLateralDriftInFreeMotion) {
  BodyConfig b;
  b.k_v = b.k_w = 20.0;
  Physics p;
  p.addRobot(b, {0, 0, 0});
  p.addRobot(b, {0, 5, core::kPi / 4});
  p.setCommand(0, 1.2, 0.0);
  double worst_lat = 0.0, worst_y = 0.0;
  for (int i = 0; i < 4000; ++i) {
    // Robot 1 slaloms: sideways slip would show up when it turns hard.
    p.setCommand(1, 0.8, 2.5 * std::sin(i * 1e-3 * 3.0));
    p.step();
    worst_lat =
        std::max({worst_lat, std::abs(p.state(0).v_lateral), std::abs(p.state(1).v_lateral)});
    worst_y = std::max(worst_y, std::abs(p.state(0).pose.y));
  }
  EXPECT_LT(worst_lat, 1e-9);
  EXPECT_LT(worst_y, 1e-9);
  // Distance lost to the drive: F saturates (Fmax = 10) until the error is
  // u = Fmax / (m k_v) = 0.5, then the error decays with rate k_v = 20.
  const double u = 0.5, t1 = (1.2 - u) / 10.0;
  const double deficit = 1.2 * t1 - 10.0 * t1 * t1 / 2 + u / 20.0;
  EXPECT_NEAR(p.state(0).pose.x, 1.2 * 4.0 - deficit, 2e-3);
  EXPECT_TRUE(p.contacts().empty());
}

TEST(Physics, LimitsOnVelocityForceAndTorque) {
  BodyConfig b;
  b.limits.vmax = 0.8;
  b.limits.wmax = 1.5;
  b.limits.Fmax = 1.0;
  b.limits.Tmax = 2.0;
  Physics p;
  p.addRobot(b, {0, 0, 0});
  p.setCommand(0, 5.0, -9.0);
  run(p, 0.4);  // |F| ≤ 1 ⇒ v ≤ 0.4 after 0.4 s; |T| ≤ 2 ⇒ |w| ≤ 0.8
  EXPECT_NEAR(p.state(0).v, 0.4, 1e-3);
  EXPECT_NEAR(p.state(0).w, -0.8, 1e-3);
  run(p, 3.0);
  EXPECT_LE(p.state(0).v, 0.8 + 1e-12);
  EXPECT_NEAR(p.state(0).v, 0.8, 1e-6);
  EXPECT_NEAR(p.state(0).w, -1.5, 1e-6);
}

TEST(Physics, FirstOrderTrackingOfEq21) {
  BodyConfig b;
  b.k_v = 20.0;
  Physics p;
  p.addRobot(b, {0, 0, 0});
  p.setCommand(0, 0.2, 0.0);  // F = k_v (0.2 − v) ≤ 4 N < Fmax: unsaturated
  run(p, 0.05);
  EXPECT_NEAR(p.state(0).v, 0.2 * (1 - std::exp(-20.0 * 0.05)), 2e-3);
}

TEST(Physics, RobotCollisionsAreDetected) {
  Physics p;
  p.addRobot(BodyConfig{}, {0, 0, 0});
  p.addRobot(BodyConfig{}, {1.0, 0, core::kPi});  // face to face, 1 m apart
  p.addRobot(BodyConfig{}, {0, 4, 0});            // far away
  p.setCommand(0, 0.5, 0);
  p.setCommand(1, 0.5, 0);
  double first_contact = -1.0;
  double min_gap = 1e9;
  for (int i = 0; i < 2000; ++i) {
    p.step();
    const double gap = p.state(1).pose.x - p.state(0).pose.x - 0.30;  // hull length
    min_gap = std::min(min_gap, gap);
    if (first_contact < 0 && !p.contacts().empty()) {
      first_contact = p.time();
      ASSERT_EQ(p.contacts().size(), 1u);
      EXPECT_EQ(p.contacts()[0].a, 0);
      EXPECT_EQ(p.contacts()[0].b, 1);
      EXPECT_NEAR(p.contacts()[0].x, 0.5, 0.05);
    }
  }
  // Closing speed ≈ 1 m/s over a 0.7 m gap (minus the drive's lag).
  EXPECT_GT(first_contact, 0.6);
  EXPECT_LT(first_contact, 0.9);
  EXPECT_GT(min_gap, -0.02) << "hulls must not pass through each other";
  EXPECT_NEAR(p.state(2).pose.y, 4.0, 1e-9);
}

TEST(Physics, SameInputsGiveBitIdenticalStates) {
  auto simulate = [] {
    Physics p;
    for (int k = 0; k < 4; ++k) p.addRobot(BodyConfig{}, {0.4 * k, 0.1 * k, 0.3 * k});
    std::vector<world::BodyState> out;
    for (int i = 0; i < 3000; ++i) {
      for (int k = 0; k < 4; ++k) p.setCommand(k, 0.6 + 0.1 * k, std::sin(0.002 * i + k));
      p.step();
    }
    for (int k = 0; k < 4; ++k) out.push_back(p.state(k));
    return out;
  };
  const auto a = simulate(), b = simulate();
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].pose.x, b[k].pose.x);
    EXPECT_EQ(a[k].pose.y, b[k].pose.y);
    EXPECT_EQ(a[k].pose.theta, b[k].pose.theta);
    EXPECT_EQ(a[k].v, b[k].v);
    EXPECT_EQ(a[k].w, b[k].w);
  }
}

TEST(Physics, NonFiniteCommandBrakes) {
  Physics p;
  p.addRobot(BodyConfig{}, {0, 0, 0});
  p.setCommand(0, 1.0, 0.0);
  run(p, 1.0);
  p.setCommand(0, std::nan(""), 0.0);
  run(p, 1.0);
  EXPECT_NEAR(p.state(0).v, 0.0, 1e-6);
  EXPECT_THROW(p.setCommand(7, 0, 0), core::InputError);
}
