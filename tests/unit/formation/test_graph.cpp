#include <gtest/gtest.h>

#include "visform/core/error.hpp"
#include "visform/formation/graph.hpp"

using namespace visform::formation;

namespace {
Graph sevenRobots() {
  Graph g;
  for (int i = 1; i <= 7; ++i) g.addRobot(i);
  g.setSpec(2, {{1}, 1.2, 0.5236, {}});
  g.setSpec(3, {{1}, 1.5, -1.0472, {}});
  g.setSpec(4, {{2}, 1.2, 0.0, {}});
  g.setSpec(7, {{3}, 1.5, -1.0472, {}});
  g.setSpec(5, {{1, 2}, 2.7514, 2.0938, 1});
  g.setSpec(6, {{1, 3}, 1.6125, 1.3306, {}});
  return g;
}
bool mentions(const std::vector<Issue>& v, const std::string& where, const std::string& what) {
  for (const auto& i : v)
    if (i.where == where && i.reason.find(what) != std::string::npos) return true;
  return false;
}
}  // namespace

TEST(Graph, SevenRobotFormationIsValidAndOrdered) {
  Graph g = sevenRobots();
  EXPECT_TRUE(g.validate().empty());
  auto order = g.topologicalOrder();
  ASSERT_EQ(order.size(), 7u);
  auto pos = [&](int id) { return std::find(order.begin(), order.end(), id) - order.begin(); };
  for (int r : g.robots())
    for (int l : g.leadersOf(r)) EXPECT_LT(pos(l), pos(r)) << l << " before " << r;
  EXPECT_TRUE(g.isFormationLeader(1));
  EXPECT_EQ(g.inDegree(5), 2);
  EXPECT_EQ(g.followersOf(1), (std::vector<int>{2, 3, 5, 6}));
}

TEST(Graph, CycleIsReportedWithTheEdge) {
  Graph g;
  for (int i = 1; i <= 3; ++i) g.addRobot(i);
  g.setSpec(2, {{1}, 1.0, 0.0, {}});
  g.setSpec(3, {{2}, 1.0, 0.0, {}});
  g.setSpec(1, {{3}, 1.0, 0.0, {}});
  auto issues = g.validate();
  ASSERT_FALSE(issues.empty());
  bool cycle = false;
  for (auto& i : issues) cycle |= i.reason.find("cycle") != std::string::npos;
  EXPECT_TRUE(cycle);
  EXPECT_TRUE(mentions(issues, "formation", "no leader"));
  EXPECT_THROW(g.topologicalOrder(), visform::core::InputError);
}

TEST(Graph, BadEdgesAreNamed) {
  Graph g;
  for (int i = 1; i <= 5; ++i) g.addRobot(i);
  g.setSpec(2, {{9}, 1.0, 0.0, {}});
  g.setSpec(3, {{1, 2, 4}, 1.0, 1.0, {}});
  g.setSpec(4, {{1}, 0.1, 0.0, {}});
  g.setSpec(5, {{1}, 1.0, 4.0, {}});
  auto issues = g.validate();
  EXPECT_TRUE(mentions(issues, "edge 9 -> 2", "not a robot"));
  EXPECT_TRUE(mentions(issues, "robot 3", "3 leaders"));
  EXPECT_TRUE(mentions(issues, "edge 1 -> 4", "outside"));
  EXPECT_TRUE(mentions(issues, "edge 1 -> 5", "alpha"));
}

TEST(Graph, DegenerateTwoLeaderTriangleIsRejected) {
  Graph g;
  for (int i = 1; i <= 3; ++i) g.addRobot(i);
  g.setSpec(2, {{1}, 2.0, 0.0, {}});
  g.setSpec(3, {{1, 2}, 1.0, 1.0, {}});  // 1 + 1 = 2: collinear, sin(delta) = 0
  EXPECT_TRUE(mentions(g.validate(), "robot 3", "triangle"));
  g.setSpec(3, {{1, 2}, 1.5, 1.5, {}});
  EXPECT_TRUE(g.validate().empty());
}
