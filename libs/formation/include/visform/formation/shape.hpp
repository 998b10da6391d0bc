#pragma once
// The designed shape of a formation: where each robot stands, relative to its
// formation leader, when the whole team drives straight ahead in formation
// (every heading 0, leader at the origin, x ahead, y left). It is the plan that
// every robot reads from the scenario, not a measurement: a two-leader
// follower that loses one leader uses it to keep its designed place relative
// to the other (services/controller), instead of freezing wherever it was.

#include <Eigen/Core>
#include <map>
#include <optional>

#include "visform/formation/graph.hpp"

namespace visform::formation {

struct ShapePoint {
  Eigen::Vector2d axle = Eigen::Vector2d::Zero();  // axle centre in its root leader's frame [m]
  int root = 0;                                    // the formation leader it is placed against
};

// Axle positions of every robot reachable from a formation leader; `d` gives
// each robot's camera offset ahead of the axle (missing: 0). A two-leader spec
// has two mirror places (the intersections of two circles about the leaders):
// the one behind the leaders (smaller x) is taken, and robots whose spec has
// no place at all (circles that do not meet, leaders of different roots) are
// left out, as is everything placed against them.
std::map<int, ShapePoint> designedShape(const Graph& g, const std::map<int, double>& d);

// The leader–follower spec (ell, alpha, eq 5.1–5.2) that holds `follower`
// at its designed place relative to `leader`, or nullopt if either is not
// placed (or they belong to different roots).
struct LfSpec {
  double ell = 0.0, alpha = 0.0;
};
std::optional<LfSpec> designedLfSpec(const std::map<int, ShapePoint>& shape, int leader,
                                     int follower, double follower_d);

}  // namespace visform::formation
