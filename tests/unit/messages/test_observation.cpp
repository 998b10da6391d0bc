// messages::toMessage: every field of visform::msg::RobotObservation.
#include <gtest/gtest.h>

#include "visform/messages/observation.hpp"

namespace visform::messages {
namespace {

vision::FormationVariables vars() {
  vision::FormationVariables v;
  v.pc = {0.1, -0.2, 1.5};
  v.theta_m = 0.3;
  v.theta_t = -0.05;
  v.ell = 1.51;
  v.alpha = -0.35;
  v.theta = 0.4;
  return v;
}

TEST(ToMessage, AnExactObservationHasNoCovarianceFacesOrReprojectionError) {
  const auto m = toMessage(3, vars());
  EXPECT_EQ(m.robot_id(), 3u);
  EXPECT_DOUBLE_EQ(m.ell(), 1.51);
  EXPECT_DOUBLE_EQ(m.alpha(), -0.35);
  EXPECT_DOUBLE_EQ(m.theta(), 0.4);
  EXPECT_DOUBLE_EQ(m.theta_t(), -0.05);
  EXPECT_DOUBLE_EQ(m.theta_m(), 0.3);
  EXPECT_DOUBLE_EQ(m.xc(), 0.1);
  EXPECT_DOUBLE_EQ(m.yc(), -0.2);
  EXPECT_DOUBLE_EQ(m.zc(), 1.5);
  for (double c : m.covariance()) EXPECT_EQ(c, 0.0);
  EXPECT_TRUE(m.faces().empty());
  EXPECT_EQ(m.reprojection_error(), 0.0);
}

TEST(ToMessage, ASeenRobotCarriesCovarianceRowMajorAtMostEightFacesAndItsError) {
  vision::RobotObservation seen;
  seen.robot = 7;
  seen.vars = vars();
  for (int i = 0; i < 9; ++i) seen.covariance(i / 3, i % 3) = 10.0 * (i / 3) + (i % 3);
  seen.faces = {2, 3, 4, 5, 6, 7, 0, 1, 2, 3};
  seen.reproj_rms = 0.42;
  const auto m = toMessage(seen);
  EXPECT_EQ(m.robot_id(), 7u);
  EXPECT_DOUBLE_EQ(m.theta_m(), 0.3);
  EXPECT_DOUBLE_EQ(m.covariance()[1], 1.0);   // (0, 1)
  EXPECT_DOUBLE_EQ(m.covariance()[3], 10.0);  // (1, 0)
  EXPECT_DOUBLE_EQ(m.covariance()[8], 22.0);  // (2, 2)
  ASSERT_EQ(m.faces().size(), 8u) << "the message holds 8";
  EXPECT_EQ(m.faces()[0], 2u);
  EXPECT_EQ(m.faces()[7], 1u);
  EXPECT_DOUBLE_EQ(m.reprojection_error(), 0.42);
}

}  // namespace
}  // namespace visform::messages
