#pragma once
// How a follower holds its spec when the leader keeps maneuvering, where a
// single settle time says little: its chain depth, and its errors from the
// first time it settled to the end of the run.

#include <map>
#include <optional>

#include <Eigen/Core>

#include "visform/scenario/scenario.hpp"

namespace visform::metrics {

// A follower has first settled once its errors stay inside the settle band
// (kSettleEll, kSettleAlpha of summary.hpp) for this long [s], or to the end
// of a shorter run. One sample inside the band while the error swings through
// zero does not count.
inline constexpr double kFirstSettleHold = 1.0;

// Chain depth of every robot: 0 for a formation leader, 1 + the deepest of
// its leaders for a follower (the number of links between it and the
// formation leader along the longest path of the formation graph).
std::map<int, int> chainDepths(const scenario::Scenario& sc);

struct BandStats {
  std::optional<double> first_settle_s;  // nullopt: never settled
  // Over [first_settle_s, end]; zero when never settled.
  Eigen::Vector2d rms_after = Eigen::Vector2d::Zero();
  Eigen::Vector2d peak_after = Eigen::Vector2d::Zero();
  double in_band_fraction = 0.0;  // of the samples from first_settle_s on
};

// e[n] is the follower's error at t[n]; band2 the band of its second row
// (kSettleAlpha for lf, kSettleEll for 2lf).
BandStats bandStats(const std::vector<double>& t, const std::vector<Eigen::Vector2d>& e, double band2);

}  // namespace visform::metrics
