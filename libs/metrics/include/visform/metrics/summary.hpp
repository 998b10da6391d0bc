#pragma once
// summary.json: the headline numbers of a run, in the schema every tool of
// visform shares (README, "Run folders").

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "visform/metrics/run_log.hpp"

namespace visform::metrics {

inline constexpr double kSettleEll = 0.05;    // [m]   settle band on ell errors
inline constexpr double kSettleAlpha = 0.05;  // [rad] settle band on alpha errors
inline constexpr double kSteadyWindow = 5.0;  // [s]   RMS over the last seconds

struct FollowerSummary {
  int id = 0;
  std::string mode;  // "lf" | "2lf"
  std::vector<int> leaders;
  std::optional<double> settle_time_s;
  Eigen::Vector2d rms_last5s = Eigen::Vector2d::Zero();
  double max_abs_v = 0.0, max_abs_w = 0.0;
  double peak_abs_e1 = 0.0, peak_abs_e2 = 0.0;  // transient peaks (|e| maximum over the run)
  // For maneuvering leaders (band.hpp): chain depth (1 + the deepest leader's),
  // and from the first settle (errors inside the band for kFirstSettleHold) on:
  // RMS and peak of each error and the fraction of samples inside the band.
  int chain_depth = 1;
  std::optional<double> first_settle_s;
  Eigen::Vector2d rms_after_settle = Eigen::Vector2d::Zero();
  Eigen::Vector2d peak_after_settle = Eigen::Vector2d::Zero();
  std::optional<double> in_band_fraction;  // nullopt: never settled
};

struct Summary {
  std::string scenario;
  double duration_s = 0.0, dt_s = 0.0;
  std::vector<FollowerSummary> followers;
  double min_pair_distance_m = 0.0;
  int collisions = 0;  // episodes in which two robots' bodies (oriented boxes) overlap
  double max_abs_v = 0.0, max_abs_w = 0.0;  // over all robots
};

Summary summarize(const scenario::Scenario& sc, const TrajectoryLog& log, const ErrorLog& errors);
nlohmann::json toJson(const Summary& s);
// A table for the terminal: one line per follower.
std::string formatTable(const Summary& s);

}  // namespace visform::metrics
