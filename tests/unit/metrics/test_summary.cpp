#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "visform/metrics/summary.hpp"

using namespace visform;

namespace {
const char* kPair = R"(
time: {dt: 0.1, duration: 10}
robots:
  - {id: 1, pose: [0, 0, 0], trajectory: {type: line, v: 1}}
  - {id: 2, pose: [-2, 0, 0], follow: {leader: 1, ell: 1.0, alpha: 0}}
)";

// Leader moves at 1 m/s; follower sits still until t = 4, then keeps 1 m behind.
metrics::TrajectoryLog pairLog() {
  metrics::TrajectoryLog log;
  log.ids = {1, 2};
  for (int n = 0; n <= 100; ++n) {
    const double t = 0.1 * n;
    const double fx = t < 4.0 ? -2.0 : t - 1.0 + (t < 4.05 ? 0.0 : 0.01);
    log.append(t, {{t, 0, 0, 1.0, 0}, {fx, 0, 0, t < 4 ? 0.0 : 1.0, 0}});
  }
  return log;
}
}  // namespace

TEST(Summary, SettleTimeRmsAndDistances) {
  auto sc = scenario::parseScenario(kPair, "pair.yaml");
  auto log = pairLog();
  auto err = metrics::computeErrors(sc, log);
  ASSERT_EQ(err.followers, std::vector<int>{2});
  EXPECT_NEAR(err.e[0][0][0], 1.0 - 2.0, 1e-12);  // ell 2 at t = 0: e = 1 − 2
  auto s = metrics::summarize(sc, log, err);
  ASSERT_EQ(s.followers.size(), 1u);
  ASSERT_TRUE(s.followers[0].settle_time_s.has_value());
  EXPECT_NEAR(*s.followers[0].settle_time_s, 4.0, 1e-9);
  EXPECT_NEAR(s.followers[0].rms_last5s[0], 0.01, 1e-9);  // 0.99 m instead of 1
  EXPECT_NEAR(s.followers[0].rms_last5s[1], 0.0, 1e-12);
  EXPECT_NEAR(s.min_pair_distance_m, 0.99, 1e-9);
  EXPECT_EQ(s.collisions, 0);
  EXPECT_EQ(s.followers[0].mode, "lf");
  auto j = metrics::toJson(s);
  EXPECT_EQ(j["followers"][0]["leaders"][0], 1);
  EXPECT_FALSE(j["followers"][0]["settle_time_s"].is_null());
}

TEST(Summary, NeverSettledIsNullAndCollisionsCount) {
  auto sc = scenario::parseScenario(kPair, "pair.yaml");
  metrics::TrajectoryLog log;
  log.ids = {1, 2};
  for (int n = 0; n <= 20; ++n) {
    const double gap = (n % 10 < 5) ? 0.1 : 2.0;  // touching twice
    log.append(0.1 * n, {{0, 0, 0, 0, 0}, {-gap, 0, 0, 0, 0}});
  }
  auto s = metrics::summarize(sc, log, metrics::computeErrors(sc, log));
  EXPECT_FALSE(s.followers[0].settle_time_s.has_value());
  EXPECT_TRUE(metrics::toJson(s)["followers"][0]["settle_time_s"].is_null());
  EXPECT_EQ(s.collisions, 3);
}

TEST(Summary, CollisionsUseTheBodiesOrientedBoxes) {
  // Default bodies 0.50 x 0.46 m. Diagonal corner contact 0.60 m apart: a
  // collision (circles inscribed in the bodies would miss it). Turned 45°
  // at 0.68 m: the boxes' bounding squares overlap, the bodies do not.
  auto sc = scenario::parseScenario(kPair, "pair.yaml");
  auto count = [&](metrics::RobotSample b) {
    metrics::TrajectoryLog log;
    log.ids = {1, 2};
    log.append(0.0, {{0, 0, 0, 0, 0}, b});
    log.append(0.1, {{0, 0, 0, 0, 0}, {-5, 0, 0, 0, 0}});
    return metrics::summarize(sc, log, metrics::computeErrors(sc, log)).collisions;
  };
  EXPECT_EQ(count({0.45, 0.40, 0, 0, 0}), 1);
  EXPECT_EQ(count({0.50, 0.42, M_PI / 4, 0, 0}), 0);
  EXPECT_EQ(count({0.51, 0.0, 0, 0, 0}), 0);   // in line, 1 cm apart
  EXPECT_EQ(count({0.49, 0.0, 0, 0, 0}), 1);   // in line, 1 cm overlap
  EXPECT_EQ(count({0.0, 0.45, 0, 0, 0}), 1);   // side by side, 1 cm overlap
  EXPECT_EQ(count({0.0, 0.47, 0, 0, 0}), 0);
}

TEST(RunLog, CsvRoundTrip) {
  auto log = pairLog();
  log.rows[3][1].alive = false;
  const auto path = std::filesystem::temp_directory_path() / "visform_test_traj.csv";
  metrics::writeTrajectoryCsv(path.string(), log, true);
  auto back = metrics::readTrajectoryCsv(path.string());
  ASSERT_EQ(back.ids, log.ids);
  ASSERT_EQ(back.t.size(), log.t.size());
  EXPECT_NEAR(back.rows[50][0].x, log.rows[50][0].x, 1e-9);
  EXPECT_FALSE(back.rows[3][1].alive);
  EXPECT_TRUE(back.rows[4][1].alive);
  std::filesystem::remove(path);
}
