// The string-stability report (metrics/string_report.hpp): per link, the
// follower's position error over its leader's.

#include <cmath>

#include <gtest/gtest.h>

#include "visform/metrics/string_report.hpp"

using namespace visform;

namespace {

const char* kChain = R"(
time: {dt: 0.1, duration: 4}
robots:
  - {id: 1, pose: [0, 0, 0], trajectory: {type: line, v: 1}}
  - {id: 2, pose: [-1, 0, 0], follow: {leader: 1, ell: 1.0, alpha: 0}}
  - {id: 3, pose: [-2, 0, 0], follow: {leader: 2, ell: 1.0, alpha: 0}}
  - {id: 4, pose: [-3, 0, 0], follow: {leader: 3, ell: 1.0, alpha: 0}}
)";

}  // namespace

TEST(StringReport, RatiosOfEachLinkAndTheWorst) {
  const auto sc = scenario::parseScenario(kChain, "chain.yaml");
  // Errors set by hand: ell errors of 0.1, 0.05, 0.2 m (robots 2, 3, 4) at t = 1 s,
  // alpha errors of 0.1 rad at t = 2 s for robot 3 (0.1 m at ell 1).
  metrics::TrajectoryLog log;
  log.ids = {1, 2, 3, 4};
  metrics::ErrorLog err;
  err.followers = {2, 3, 4};
  for (int n = 0; n <= 40; ++n) {
    const double t = 0.1 * n;
    log.append(t, std::vector<metrics::RobotSample>(4));
    std::vector<Eigen::Vector2d> e(3, Eigen::Vector2d::Zero());
    if (n == 10) e = {Eigen::Vector2d(0.1, 0), Eigen::Vector2d(0.05, 0), Eigen::Vector2d(0.2, 0)};
    if (n == 20) e[1] = Eigen::Vector2d(0.0, 0.1);
    err.e.push_back(e);
  }
  const auto r = metrics::stringReport(sc, log, err);
  ASSERT_EQ(r.links.size(), 3u);
  EXPECT_EQ(r.links[0].depth, 1);
  EXPECT_FALSE(r.links[0].peak_ratio.has_value());  // its leader is the formation leader
  EXPECT_NEAR(r.links[1].peak_m, 0.1, 1e-12);        // the alpha error in metres
  EXPECT_NEAR(*r.links[1].peak_ratio, 1.0, 1e-12);
  EXPECT_NEAR(*r.links[2].peak_ratio, 2.0, 1e-12);
  EXPECT_NEAR(*r.links[1].rms_ratio, std::sqrt(0.05 * 0.05 + 0.1 * 0.1) / 0.1, 1e-9);
  ASSERT_TRUE(r.worst_peak_ratio.has_value());
  EXPECT_NEAR(*r.worst_peak_ratio, 2.0, 1e-12);
  EXPECT_EQ(r.worst_peak_follower, 4);
  ASSERT_EQ(r.depths.size(), 3u);
  EXPECT_NEAR(r.depths[2].max_peak_m, 0.2, 1e-12);
  const auto j = metrics::toJson(r);
  EXPECT_NEAR(j["worst_peak_ratio"].get<double>(), 2.0, 1e-12);
  EXPECT_TRUE(j["links"][0]["peak_ratio"].is_null());
  EXPECT_NE(metrics::formatTable(r).find("worst link: peak ratio 2.000 (robot 4)"), std::string::npos);
  // A window that starts after the disturbance: round-off only, no ratios.
  const auto late = metrics::stringReport(sc, log, err, 3.0);
  EXPECT_FALSE(late.worst_peak_ratio.has_value());
}
