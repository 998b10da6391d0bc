#include <gtest/gtest.h>

#include "visform/core/angles.hpp"
#include "visform/core/rng.hpp"
#include "visform/core/se2.hpp"

using namespace visform::core;

TEST(Se2, ComposeWithInverseIsIdentity) {
  Rng rng(7);
  for (int i = 0; i < 100; ++i) {
    Pose2 p{rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-kPi, kPi)};
    Pose2 e = p.compose(p.inverse());
    EXPECT_NEAR(e.x, 0, 1e-12);
    EXPECT_NEAR(e.y, 0, 1e-12);
    EXPECT_NEAR(e.theta, 0, 1e-12);
  }
}

TEST(Se2, RelativeAndTransformAgree) {
  Pose2 a{1, 2, kPi / 2}, b{1, 5, 0};
  Pose2 r = relative(a, b);  // b is 3 m along a's x axis, rotated by -pi/2
  EXPECT_NEAR(r.x, 3, 1e-12);
  EXPECT_NEAR(r.y, 0, 1e-12);
  EXPECT_NEAR(r.theta, -kPi / 2, 1e-12);
  auto p = a.inverseTransform(b.position());
  EXPECT_NEAR(p.x(), 3, 1e-12);
  auto q = a.transform(p);
  EXPECT_NEAR(q.y(), 5, 1e-12);
  EXPECT_NEAR(distance(a, b), 3, 1e-12);
  EXPECT_NEAR(a.ahead(0.5).y(), 2.5, 1e-12);
}
