// visform-vision-bench's scenes are physically possible: no robot stands
// inside another. (Before this held, 36 % of its multi-robot scenes had two
// octagons cut into each other, and every wrong ID the bench counted came
// from a quad spliced at such a cut; see test_implausible_robots.cpp.)
#include <gtest/gtest.h>

#include "scenes.hpp"
#include "visform/markers/octagon_geometry.hpp"

namespace visform::bench {
namespace {

TEST(BenchScenes, RobotsNeverOverlap) {
  const BenchCamera cam;
  const double minAxisDist = 2.0 * markers::OctagonGeometry{}.apothem;
  for (std::uint64_t seed : {7u, 11u}) {
    core::Rng rng(seed);
    int multi = 0;
    for (int k = 0; k < 4000; ++k) {
      const BenchScene s = makeScene(k, rng, cam, 10);
      if (s.robots.size() > 1) ++multi;
      for (std::size_t i = 0; i < s.robots.size(); ++i) {
        for (std::size_t j = 0; j < i; ++j) {
          EXPECT_FALSE(robotsOverlap(s.robots[i], s.robots[j])) << "frame " << k;
          // The octagons themselves (inscribed circles) are apart too.
          EXPECT_GE((octagonAxis(s.robots[i]) - octagonAxis(s.robots[j])).norm(), minAxisDist);
        }
      }
    }
    EXPECT_EQ(multi, 2000);  // layouts 3 and 7 still every other frame
  }
}

TEST(BenchScenes, OverlapTestSeesTouchingBodies) {
  const BenchCamera cam;
  core::Rng rng(1);
  PlacedRobot a = makeScene(0, rng, cam, 10).robots.front();
  PlacedRobot b = a;
  b.pose.y += 0.3;  // bodies 0.34 m wide: these two would intersect
  EXPECT_TRUE(robotsOverlap(a, b));
  b.pose.y = a.pose.y + 0.6;
  EXPECT_FALSE(robotsOverlap(a, b));
}

}  // namespace
}  // namespace visform::bench
