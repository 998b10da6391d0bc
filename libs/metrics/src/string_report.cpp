#include "visform/metrics/string_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>

#include "visform/metrics/band.hpp"

namespace visform::metrics {

StringReport stringReport(const scenario::Scenario& sc, const TrajectoryLog& log,
                          const ErrorLog& errors, double from_s) {
  StringReport r;
  r.scenario = sc.name;
  r.from_s = from_s;
  r.to_s = log.t.empty() ? 0.0 : log.t.back();
  const auto depth = chainDepths(sc);
  std::map<int, std::size_t> index;  // follower -> position in r.links
  for (std::size_t f = 0; f < errors.followers.size(); ++f) {
    const int id = errors.followers[f];
    const auto& spec = *sc.robot(id).follow;
    LinkStats s;
    s.follower = id;
    s.leaders = spec.leaders;
    s.depth = depth.at(id);
    const double scale = spec.leaders.size() == 1 ? spec.ell : 1.0;  // alpha row in metres
    double sq = 0.0;
    Eigen::Vector2d sq2 = Eigen::Vector2d::Zero();
    int n = 0;
    for (std::size_t k = 0; k < errors.e.size() && k < log.t.size(); ++k) {
      if (log.t[k] < from_s - 1e-9) continue;
      const Eigen::Vector2d& e = errors.e[k][f];
      const double pos = std::hypot(e[0], scale * e[1]);
      s.peak_m = std::max(s.peak_m, pos);
      s.peak = s.peak.cwiseMax(e.cwiseAbs());
      sq += pos * pos;
      sq2 += e.cwiseAbs2();
      ++n;
    }
    if (n > 0) {
      s.rms_m = std::sqrt(sq / n);
      s.rms = (sq2 / n).cwiseSqrt();
    }
    index[id] = r.links.size();
    r.links.push_back(s);
  }
  for (auto& s : r.links) {
    double lp = -1.0, lr = -1.0;  // the leaders' largest peak and RMS
    for (int l : s.leaders) {
      const auto it = index.find(l);
      if (it == index.end()) continue;  // a formation leader: no error of its own
      lp = std::max(lp, r.links[it->second].peak_m);
      lr = std::max(lr, r.links[it->second].rms_m);
    }
    if (lp >= kStringRatioFloor) s.peak_ratio = s.peak_m / lp;
    if (lr >= kStringRatioFloor) s.rms_ratio = s.rms_m / lr;
    if (s.peak_ratio && (!r.worst_peak_ratio || *s.peak_ratio > *r.worst_peak_ratio)) {
      r.worst_peak_ratio = s.peak_ratio;
      r.worst_peak_follower = s.follower;
    }
    if (s.rms_ratio && (!r.worst_rms_ratio || *s.rms_ratio > *r.worst_rms_ratio))
      r.worst_rms_ratio = s.rms_ratio;
    if (static_cast<int>(r.depths.size()) < s.depth) r.depths.resize(s.depth);
    DepthStats& d = r.depths[s.depth - 1];
    d.depth = s.depth;
    ++d.followers;
    d.max_peak_m = std::max(d.max_peak_m, s.peak_m);
    d.max_rms_m = std::max(d.max_rms_m, s.rms_m);
  }
  for (std::size_t i = 0; i < r.depths.size(); ++i) r.depths[i].depth = static_cast<int>(i) + 1;
  return r;
}

nlohmann::json toJson(const StringReport& r) {
  auto opt = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  nlohmann::json j;
  j["scenario"] = r.scenario;
  j["window_s"] = {r.from_s, r.to_s};
  j["links"] = nlohmann::json::array();
  for (const auto& s : r.links) {
    j["links"].push_back({{"follower", s.follower},
                          {"leaders", s.leaders},
                          {"depth", s.depth},
                          {"peak_m", s.peak_m},
                          {"rms_m", s.rms_m},
                          {"peak_abs_e", {s.peak[0], s.peak[1]}},
                          {"rms_e", {s.rms[0], s.rms[1]}},
                          {"peak_ratio", opt(s.peak_ratio)},
                          {"rms_ratio", opt(s.rms_ratio)}});
  }
  j["depths"] = nlohmann::json::array();
  for (const auto& d : r.depths)
    j["depths"].push_back({{"depth", d.depth},
                           {"followers", d.followers},
                           {"max_peak_m", d.max_peak_m},
                           {"max_rms_m", d.max_rms_m}});
  j["worst_peak_ratio"] = opt(r.worst_peak_ratio);
  j["worst_rms_ratio"] = opt(r.worst_rms_ratio);
  j["worst_peak_follower"] = r.worst_peak_ratio ? nlohmann::json(r.worst_peak_follower) : nlohmann::json(nullptr);
  return j;
}

std::string formatTable(const StringReport& r) {
  std::string out;
  char buf[256];
  auto ratio = [](const std::optional<double>& v) {
    char b[32];
    if (v) std::snprintf(b, sizeof b, "%.3f", *v);
    else std::snprintf(b, sizeof b, "-");
    return std::string(b);
  };
  std::snprintf(buf, sizeof buf, "string stability of %s, t in [%.1f, %.1f] s (position error, m)\n",
                r.scenario.c_str(), r.from_s, r.to_s);
  out += buf;
  std::snprintf(buf, sizeof buf, "%-8s %-8s %5s %9s %9s %8s %8s\n", "follower", "leaders", "depth",
                "peak_m", "rms_m", "peak/ldr", "rms/ldr");
  out += buf;
  for (const auto& s : r.links) {
    std::string leaders;
    for (int l : s.leaders) {
      if (!leaders.empty()) leaders += ',';
      leaders += std::to_string(l);
    }
    std::snprintf(buf, sizeof buf, "%-8d %-8s %5d %9.4f %9.4f %8s %8s\n", s.follower, leaders.c_str(),
                  s.depth, s.peak_m, s.rms_m, ratio(s.peak_ratio).c_str(), ratio(s.rms_ratio).c_str());
    out += buf;
  }
  std::snprintf(buf, sizeof buf, "worst link: peak ratio %s", ratio(r.worst_peak_ratio).c_str());
  out += buf;
  if (r.worst_peak_ratio) {
    std::snprintf(buf, sizeof buf, " (robot %d)", r.worst_peak_follower);
    out += buf;
  }
  std::snprintf(buf, sizeof buf, ", rms ratio %s\n", ratio(r.worst_rms_ratio).c_str());
  out += buf;
  return out;
}

bool plotStringReport(const std::string& json_path, const std::string& png_path) {
  const std::string script = std::string(VISFORM_SOURCE_DIR) + "/scripts/plot_string";
  if (!std::filesystem::exists(script)) {
    std::cerr << "visform: no string plot: " << script << " not found\n";
    return false;
  }
  // Debian's interpreter has python3-matplotlib (scripts/setup), as plotRunFolder.
  const std::string python =
      std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string cmd = python + " '" + script + "' '" + png_path + "' '" + json_path + "' > /dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    std::cerr << "visform: string plot failed: " << cmd << "\n";
    return false;
  }
  return true;
}

}  // namespace visform::metrics
