// The high-gain observer on sampled measurements (issue "Foundation", §5.5
// sampling): the sampled-data HGO settles OFB on the circle at 10 and 30 ms
// measurement periods, while the naive zero-order hold with the thesis'
// epsilon = 0.001 estimates rates of about zero and does not settle.

#include <gtest/gtest.h>

#include "ideal_sim.hpp"
#include "visform/metrics/summary.hpp"

using namespace visform;

namespace {
metrics::Summary runWith(double eps, double period, bool hold_as_fresh) {
  auto sc = scenario::loadScenario(std::string(VISFORM_SOURCE_DIR) +
                                   "/deploy/scenarios/thesis/lf3-circle-ofb-eps0.1-d0.1.yaml");
  sc.time.measurement_period = period;
  for (auto& r : sc.robots) r.law.hgo_eps = eps;
  sim::IdealOptions opt;
  opt.hold_as_fresh = hold_as_fresh;
  const auto run = sim::runIdeal(sc, opt);
  return metrics::summarize(sc, run.trajectory, run.errors);
}

double worstSettle(const metrics::Summary& s) {
  double w = 0;
  for (const auto& f : s.followers) w = std::max(w, f.settle_time_s.value_or(1e9));
  return w;
}
}  // namespace

TEST(HgoSampling, SampledDataObserverSettlesAt10And30ms) {
  for (double period : {0.01, 0.03}) {
    const auto s = runWith(0.01, period, false);
    EXPECT_LT(worstSettle(s), 8.0) << "period " << period;
    for (const auto& f : s.followers) {
      EXPECT_LT(f.rms_last5s[0], 0.02) << "period " << period;
      EXPECT_LT(f.rms_last5s[1], 0.02) << "period " << period;
    }
  }
}

TEST(HgoSampling, NaiveHoldWithTinyEpsilonFailsOnTheCircle) {
  const auto naive = runWith(0.001, 0.03, true);
  const auto proper = runWith(0.001, 0.03, false);
  EXPECT_GT(worstSettle(naive), 20.0);  // never settles within the run
  double rms_naive = 0, rms_proper = 0;
  for (const auto& f : naive.followers) rms_naive = std::max(rms_naive, f.rms_last5s.norm());
  for (const auto& f : proper.followers) rms_proper = std::max(rms_proper, f.rms_last5s.norm());
  EXPECT_GT(rms_naive, 5 * rms_proper);
}
