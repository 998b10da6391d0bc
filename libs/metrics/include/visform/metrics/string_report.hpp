#pragma once
// String stability of a formation, measured: how much each leader–follower
// link amplifies its leader's error. For every follower, the peak and RMS of
// its position error over a window of the run, and their ratios to those of
// its leader (a follower itself); a chain is string stable when no ratio
// exceeds 1 (errors do not grow with depth).
//
// The position error puts both rows of a spec in metres: for lf
// sqrt(e_ell^2 + (ell_d e_alpha)^2), the distance between the camera and its
// place; for 2lf sqrt(e_ik^2 + e_jk^2).

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "visform/metrics/run_log.hpp"

namespace visform::metrics {

// A leader whose error peak (or RMS) is below this [m] gives no ratio: that
// is round-off, not a disturbance to propagate.
inline constexpr double kStringRatioFloor = 1e-6;

struct LinkStats {
  int follower = 0;
  std::vector<int> leaders;
  int depth = 1;
  double peak_m = 0.0, rms_m = 0.0;        // position error
  Eigen::Vector2d peak = Eigen::Vector2d::Zero();  // |e1|, |e2| maxima
  Eigen::Vector2d rms = Eigen::Vector2d::Zero();
  // Over the leader's (for 2lf the larger of its follower leaders'); nullopt
  // when every leader is a formation leader or below kStringRatioFloor.
  std::optional<double> peak_ratio, rms_ratio;
};

struct DepthStats {
  int depth = 0;
  int followers = 0;
  double max_peak_m = 0.0, max_rms_m = 0.0;
};

struct StringReport {
  std::string scenario;
  double from_s = 0.0, to_s = 0.0;  // the window
  std::vector<LinkStats> links;     // in topological order
  std::vector<DepthStats> depths;   // 1, 2, ...
  std::optional<double> worst_peak_ratio, worst_rms_ratio;
  int worst_peak_follower = 0;      // whose link has worst_peak_ratio
};

// Over the samples with t >= from_s.
StringReport stringReport(const scenario::Scenario& sc, const TrajectoryLog& log,
                          const ErrorLog& errors, double from_s = 0.0);
nlohmann::json toJson(const StringReport& r);
std::string formatTable(const StringReport& r);

// Renders scripts/plot_string for one report (error against depth). Returns
// false, and says why on stderr, when plotting is not possible.
bool plotStringReport(const std::string& json_path, const std::string& png_path);

}  // namespace visform::metrics
