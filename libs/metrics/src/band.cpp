#include "visform/metrics/band.hpp"

#include <algorithm>
#include <cmath>

#include "visform/metrics/summary.hpp"

namespace visform::metrics {

std::map<int, int> chainDepths(const scenario::Scenario& sc) {
  std::map<int, int> depth;
  // Topological order: every leader's depth is known before its followers'.
  for (int id : sc.graph.topologicalOrder()) {
    const auto& r = sc.robot(id);
    int d = 0;
    if (r.follow)
      for (int l : r.follow->leaders) d = std::max(d, depth.at(l) + 1);
    depth[id] = d;
  }
  return depth;
}

BandStats bandStats(const std::vector<double>& t, const std::vector<Eigen::Vector2d>& e, double band2) {
  BandStats s;
  const std::size_t n = std::min(t.size(), e.size());
  auto inside = [&](std::size_t i) {
    return std::abs(e[i][0]) < kSettleEll && std::abs(e[i][1]) < band2;
  };
  // The first sample from which the errors stay inside for kFirstSettleHold.
  std::optional<std::size_t> first;
  std::size_t run_start = 0;
  bool in_run = false;
  for (std::size_t i = 0; i < n && !first; ++i) {
    if (!inside(i)) {
      in_run = false;
      continue;
    }
    if (!in_run) run_start = i, in_run = true;
    if (t[i] - t[run_start] >= kFirstSettleHold - 1e-9 || i + 1 == n) first = run_start;
  }
  if (!first) return s;
  s.first_settle_s = t[*first];
  Eigen::Vector2d sq = Eigen::Vector2d::Zero();
  int count = 0, in = 0;
  for (std::size_t i = *first; i < n; ++i) {
    sq += e[i].cwiseAbs2();
    s.peak_after = s.peak_after.cwiseMax(e[i].cwiseAbs());
    in += inside(i) ? 1 : 0;
    ++count;
  }
  s.rms_after = (sq / count).cwiseSqrt();
  s.in_band_fraction = static_cast<double>(in) / count;
  return s;
}

}  // namespace visform::metrics
