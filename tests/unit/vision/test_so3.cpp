#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "visform/core/rng.hpp"
#include "visform/vision/so3.hpp"

namespace visform::vision {
namespace {

TEST(So3, ExpLogRoundTrip) {
  core::Rng rng(1);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d w(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2));
    if (w.norm() > 3.1) continue;
    const Eigen::Matrix3d R = expMap(w);
    EXPECT_NEAR((R * R.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    EXPECT_LT((logMap(R) - w).norm(), 1e-9);
  }
}

TEST(So3, DerivativesMatchFiniteDifferences) {
  core::Rng rng(2);
  for (int k = 0; k < 50; ++k) {
    Eigen::Vector3d w(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2));
    if (k == 0) w = Eigen::Vector3d::Zero();
    const auto d = expMapDerivatives(w);
    const double h = 1e-6;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(i) * h;
      const Eigen::Matrix3d fd = (expMap(w + e) - expMap(w - e)) / (2 * h);
      EXPECT_LT((fd - d[i]).norm(), 1e-8) << "w=" << w.transpose() << " i=" << i;
    }
  }
}

}  // namespace
}  // namespace visform::vision
