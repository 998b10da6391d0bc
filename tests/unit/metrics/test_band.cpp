// Chain depth, first settle and the in-band fraction (metrics/band.hpp), and
// how they reach summary.json and the table.

#include <cmath>

#include <gtest/gtest.h>

#include "visform/metrics/band.hpp"
#include "visform/metrics/summary.hpp"

using namespace visform;

namespace {

const char* kChain = R"(
time: {dt: 0.1, duration: 10}
robots:
  - {id: 1, pose: [0, 0, 0], trajectory: {type: line, v: 1}}
  - {id: 2, pose: [-2, -1, 0], follow: {leader: 1, ell: 2.0, alpha_deg: 30}}
  - {id: 3, pose: [-2, 1, 0], follow: {leader: 1, ell: 2.0, alpha_deg: -30}}
  - {id: 4, pose: [-4, -2, 0], follow: {leader: 2, ell: 2.0, alpha_deg: 30}}
  - {id: 5, pose: [-4, 0, 0], follow: {leaders: [4, 3], ell: [2.0, 2.5]}}
  - {id: 6, pose: [-6, 0, 0], follow: {leader: 5, ell: 2.0, alpha: 0}}
)";

}  // namespace

TEST(Band, ChainDepthIsTheLongestPathFromTheFormationLeader) {
  const auto sc = scenario::parseScenario(kChain, "chain.yaml");
  const auto d = metrics::chainDepths(sc);
  EXPECT_EQ(d.at(1), 0);
  EXPECT_EQ(d.at(2), 1);
  EXPECT_EQ(d.at(3), 1);
  EXPECT_EQ(d.at(4), 2);
  EXPECT_EQ(d.at(5), 3);  // 1 + max(depth 4 = 2, depth 3 = 1)
  EXPECT_EQ(d.at(6), 4);
}

TEST(Band, FirstSettleNeedsTheHoldAndTheFractionCountsFromThere) {
  // 0.1 s samples over 10 s: outside until 2 s, one sample inside at 2.5 s,
  // inside from 3 s, out again for 1 s from 6 s.
  std::vector<double> t;
  std::vector<Eigen::Vector2d> e;
  for (int n = 0; n <= 100; ++n) {
    const double tt = 0.1 * n;
    t.push_back(tt);
    const bool out = tt < 3.0 - 1e-9 && std::abs(tt - 2.5) > 1e-9;
    const bool dip = tt >= 6.0 - 1e-9 && tt < 7.0 - 1e-9;
    e.emplace_back(out ? 0.2 : (dip ? 0.01 : 0.01), dip ? 0.08 : 0.02);
  }
  const auto b = metrics::bandStats(t, e, metrics::kSettleAlpha);
  ASSERT_TRUE(b.first_settle_s.has_value());
  EXPECT_NEAR(*b.first_settle_s, 3.0, 1e-9);          // 2.5 s alone is no settle
  EXPECT_NEAR(b.in_band_fraction, 61.0 / 71.0, 1e-9);  // 71 samples from 3 s, 10 out
  EXPECT_NEAR(b.peak_after[1], 0.08, 1e-12);
  EXPECT_NEAR(b.rms_after[0], 0.01, 1e-12);
  EXPECT_NEAR(b.rms_after[1], std::sqrt((61 * 0.02 * 0.02 + 10 * 0.08 * 0.08) / 71.0), 1e-12);
}

TEST(Band, NeverSettledAndShortRuns) {
  std::vector<double> t = {0.0, 0.1, 0.2};
  std::vector<Eigen::Vector2d> out(3, Eigen::Vector2d(0.3, 0.0));
  EXPECT_FALSE(metrics::bandStats(t, out, metrics::kSettleAlpha).first_settle_s.has_value());
  // Inside to the end of a run shorter than the hold: settled from where it entered.
  std::vector<Eigen::Vector2d> late = {Eigen::Vector2d(0.3, 0), Eigen::Vector2d(0.0, 0), Eigen::Vector2d(0.0, 0)};
  const auto b = metrics::bandStats(t, late, metrics::kSettleAlpha);
  ASSERT_TRUE(b.first_settle_s.has_value());
  EXPECT_NEAR(*b.first_settle_s, 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(b.in_band_fraction, 1.0);
}

TEST(Band, SummaryCarriesTheNewFields) {
  const char* pair = R"(
time: {dt: 0.1, duration: 10}
robots:
  - {id: 1, pose: [0, 0, 0], trajectory: {type: line, v: 1}}
  - {id: 2, pose: [-2, 0, 0], follow: {leader: 1, ell: 1.0, alpha: 0}}
)";
  const auto sc = scenario::parseScenario(pair, "pair.yaml");
  metrics::TrajectoryLog log;
  log.ids = {1, 2};
  // In place (1 m behind) from 4 s, 3 cm off for 1 s at 7 s and 6 cm off from 9 s on.
  for (int n = 0; n <= 100; ++n) {
    const double t = 0.1 * n;
    const double off = t < 4 - 1e-9 ? 1.0 : (t >= 9 - 1e-9 ? 0.06 : (t >= 7 - 1e-9 && t < 8 - 1e-9 ? 0.03 : 0.0));
    log.append(t, {{t, 0, 0, 1.0, 0}, {t - 1.0 - off, 0, 0, 1.0, 0}});
  }
  const auto s = metrics::summarize(sc, log, metrics::computeErrors(sc, log));
  const auto& f = s.followers.at(0);
  EXPECT_EQ(f.chain_depth, 1);
  EXPECT_FALSE(f.settle_time_s.has_value());  // it leaves the band at 9 s for good
  ASSERT_TRUE(f.first_settle_s.has_value());
  EXPECT_NEAR(*f.first_settle_s, 4.0, 1e-9);
  ASSERT_TRUE(f.in_band_fraction.has_value());
  EXPECT_NEAR(*f.in_band_fraction, 50.0 / 61.0, 1e-9);  // 61 samples from 4 s, 11 from 9 s out
  EXPECT_NEAR(f.peak_after_settle[0], 0.06, 1e-9);
  const auto j = metrics::toJson(s);
  EXPECT_EQ(j["followers"][0]["chain_depth"], 1);
  EXPECT_NEAR(j["followers"][0]["first_settle_s"].get<double>(), 4.0, 1e-9);
  EXPECT_NEAR(j["followers"][0]["in_band_fraction"].get<double>(), 50.0 / 61.0, 1e-9);
  EXPECT_NEAR(j["followers"][0]["rms_after_settle"][0].get<double>(), f.rms_after_settle[0], 1e-12);
  EXPECT_NEAR(j["followers"][0]["peak_after_settle"][0].get<double>(), 0.06, 1e-9);
  const std::string table = metrics::formatTable(s);
  EXPECT_NE(table.find("in_band"), std::string::npos) << table;
  EXPECT_NE(table.find("82.0%"), std::string::npos) << table;
}
