#pragma once
// Bench statistics per method, and their tables, CSV, JSON and plots.

#include <array>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scenes.hpp"

namespace visform::bench {

inline constexpr int kBins = 10;  // 0.5 m distance bins over 0..5 m
inline constexpr double kBinWidth = 0.5;
int distanceBin(double range);

struct ErrorSet {
  std::vector<double> ell_pct, alpha_deg, theta_deg;
  void add(double ell, double alpha, double theta) {
    ell_pct.push_back(ell), alpha_deg.push_back(alpha), theta_deg.push_back(theta);
  }
};

struct MethodStats {
  std::string name;
  std::vector<double> ms3;    // frames with three robots in view
  std::vector<double> ms_all;  // every frame
  long wrong_ids = 0;
  long detections = 0;
  // Single-robot frames: [condition][bin].
  std::array<std::array<long, kBins>, kConditionCount> present{}, detected{};
  std::array<ErrorSet, kBins> bin_errors;  // clean single-robot frames
  // In spec (fully in view, 0.3–3 m, |relative heading| <= 80 deg), per condition.
  std::array<long, kConditionCount> spec_present{}, spec_detected{};
  std::array<ErrorSet, kConditionCount> spec_errors;
};

double percentile(std::vector<double> v, double p);

// Largest distance reached: upper edge of the farthest bin whose clean
// detection rate is >= 95 %.
double maxRange(const MethodStats& m);

nlohmann::json toJson(const std::vector<MethodStats>& methods, int frames);
void printTables(const std::vector<MethodStats>& methods, int frames);
void writeCsv(const std::vector<MethodStats>& methods, const std::filesystem::path& dir);
void writePlots(const std::vector<MethodStats>& methods, const std::filesystem::path& dir);

}  // namespace visform::bench
