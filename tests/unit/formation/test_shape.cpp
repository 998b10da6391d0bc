#include <gtest/gtest.h>

#include <cmath>

#include "visform/formation/shape.hpp"

using namespace visform::formation;

namespace {

// The arrow-head of deploy/scenarios/seven.yaml: specs made from these axle
// positions (leader frame, d = 0.1), rounded to 4 decimals as in the file.
const std::map<int, Eigen::Vector2d> kPlaces = {{1, {0, 0}},     {2, {-1, -1}}, {3, {-1, 1}},
                                                {4, {-2, -2}},   {7, {-2, 2}},  {5, {-2.4, -0.7}},
                                                {6, {-2.4, 0.7}}};

Graph arrowHead() {
  Graph g;
  for (int i = 1; i <= 7; ++i) g.addRobot(i);
  g.setSpec(2, {{1}, 1.3454, 0.838, {}});
  g.setSpec(3, {{1}, 1.3454, -0.838, {}});
  g.setSpec(4, {{2}, 1.3454, 0.838, {}});
  g.setSpec(7, {{3}, 1.3454, -0.838, {}});
  g.setSpec(5, {{1, 2}, 2.4042, 1.3342, 2});
  g.setSpec(6, {{1, 3}, 2.4042, 1.3342, 3});
  return g;
}

std::map<int, double> offsets() {
  std::map<int, double> d;
  for (int i = 1; i <= 7; ++i) d[i] = 0.1;
  return d;
}

}  // namespace

TEST(Shape, RecoversTheDesignedPlacesFromTheSpecs) {
  const auto shape = designedShape(arrowHead(), offsets());
  ASSERT_EQ(shape.size(), 7u);
  for (const auto& [id, p] : kPlaces) {
    EXPECT_NEAR(shape.at(id).axle.x(), p.x(), 2e-3) << "robot " << id;
    EXPECT_NEAR(shape.at(id).axle.y(), p.y(), 2e-3) << "robot " << id;
    EXPECT_EQ(shape.at(id).root, 1);
  }
}

TEST(Shape, TwoLeaderPlaceIsTheOneBehindTheLeaders) {
  // Mirror places of robot 5 lie on both sides of the line 1–2; the one
  // behind (x < the leaders' mid x) is taken.
  const auto shape = designedShape(arrowHead(), offsets());
  EXPECT_LT(shape.at(5).axle.x(), -2.0);
  EXPECT_LT(shape.at(6).axle.x(), -2.0);
}

TEST(Shape, LfSpecRoundTripsAnLfEdgeAndGivesTheOtherLeaderOfATwoLeaderFollower) {
  const auto shape = designedShape(arrowHead(), offsets());
  const auto s2 = designedLfSpec(shape, 1, 2, 0.1);
  ASSERT_TRUE(s2);
  EXPECT_NEAR(s2->ell, 1.3454, 1e-4);
  EXPECT_NEAR(s2->alpha, 0.838, 1e-4);
  // Robot 6's place relative to robot 3 alone: camera (-2.3, 0.7) to 3 at (-1, 1).
  const auto s63 = designedLfSpec(shape, 3, 6, 0.1);
  ASSERT_TRUE(s63);
  EXPECT_NEAR(s63->ell, std::hypot(1.3, 0.3), 2e-3);
  EXPECT_NEAR(s63->alpha, std::atan2(0.3, 1.3), 2e-3);
}

TEST(Shape, UnplaceableTwoLeaderSpecIsLeftOutWithItsFollowers) {
  Graph g;
  for (int i = 1; i <= 4; ++i) g.addRobot(i);
  g.setSpec(2, {{1}, 1.0, 0.0, {}});
  g.setSpec(3, {{1, 2}, 0.2, 0.2, {}});  // circles of 0.2 m about leaders 1 m apart: no place
  g.setSpec(4, {{3}, 1.0, 0.0, {}});
  const auto shape = designedShape(g, {});
  EXPECT_EQ(shape.count(1), 1u);
  EXPECT_EQ(shape.count(2), 1u);
  EXPECT_EQ(shape.count(3), 0u);
  EXPECT_EQ(shape.count(4), 0u);
  EXPECT_FALSE(designedLfSpec(shape, 3, 4, 0.0));
}

TEST(Shape, SeparateFormationLeadersAreSeparateRoots) {
  Graph g;
  for (int i = 1; i <= 4; ++i) g.addRobot(i);
  g.setSpec(2, {{1}, 1.0, 0.0, {}});
  g.setSpec(4, {{3}, 1.0, 0.0, {}});
  const auto shape = designedShape(g, {});
  EXPECT_EQ(shape.at(2).root, 1);
  EXPECT_EQ(shape.at(4).root, 3);
  EXPECT_FALSE(designedLfSpec(shape, 1, 4, 0.0));  // different roots: no common frame
}
