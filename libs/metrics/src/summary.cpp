#include "visform/metrics/summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "visform/metrics/band.hpp"

namespace visform::metrics {

namespace {

// Whether two robot bodies (boxes centred on the axle, length along the
// heading) overlap: separating-axis test on the four edge normals. Exact,
// unlike bounding or inscribed circles, so it agrees with the world's physics
// contacts (a diagonal brush at 0.55 m between centres counts, two robots in
// line 0.51 m apart do not).
bool bodiesOverlap(const RobotSample& a, const scenario::BodyConfig& ba, const RobotSample& b,
                   const scenario::BodyConfig& bb) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  // Each body's heading and lateral unit axes: axes[0..1] of a, axes[2..3] of b.
  const double axes[4][2] = {{std::cos(a.theta), std::sin(a.theta)},
                             {-std::sin(a.theta), std::cos(a.theta)},
                             {std::cos(b.theta), std::sin(b.theta)},
                             {-std::sin(b.theta), std::cos(b.theta)}};
  auto halfExtent = [](const double* u, const double* v, const scenario::BodyConfig& body,
                       const double* ax) {
    return 0.5 * body.length * std::abs(u[0] * ax[0] + u[1] * ax[1]) +
           0.5 * body.width * std::abs(v[0] * ax[0] + v[1] * ax[1]);
  };
  for (const auto& ax : axes) {
    const double gap = std::abs(dx * ax[0] + dy * ax[1]);
    if (gap > halfExtent(axes[0], axes[1], ba, ax) + halfExtent(axes[2], axes[3], bb, ax))
      return false;
  }
  return true;
}

}  // namespace

Summary summarize(const scenario::Scenario& sc, const TrajectoryLog& log, const ErrorLog& errors) {
  Summary s;
  s.scenario = sc.name;
  s.dt_s = sc.time.dt;
  s.duration_s = log.t.empty() ? 0.0 : log.t.back();
  const double t_end = s.duration_s;

  const auto depth = chainDepths(sc);
  for (std::size_t f = 0; f < errors.followers.size(); ++f) {
    const int id = errors.followers[f];
    const auto& spec = *sc.robot(id).follow;
    FollowerSummary fs;
    fs.id = id;
    fs.leaders = spec.leaders;
    fs.mode = spec.leaders.size() == 2 ? "2lf" : "lf";
    const double band2 = fs.mode == "2lf" ? kSettleEll : kSettleAlpha;
    const std::size_t r = log.indexOf(id);
    // Settled from the sample after the last one outside the band, if the run ends inside it.
    std::optional<std::size_t> last_out;
    double sq1 = 0, sq2 = 0;
    int n_last = 0;
    for (std::size_t n = 0; n < errors.e.size(); ++n) {
      const auto& e = errors.e[n][f];
      if (!(std::abs(e[0]) < kSettleEll && std::abs(e[1]) < band2)) last_out = n;
      if (log.t[n] >= t_end - kSteadyWindow - 1e-9) {
        sq1 += e[0] * e[0];
        sq2 += e[1] * e[1];
        ++n_last;
      }
      fs.peak_abs_e1 = std::max(fs.peak_abs_e1, std::abs(e[0]));
      fs.peak_abs_e2 = std::max(fs.peak_abs_e2, std::abs(e[1]));
      fs.max_abs_v = std::max(fs.max_abs_v, std::abs(log.rows[n][r].v));
      fs.max_abs_w = std::max(fs.max_abs_w, std::abs(log.rows[n][r].w));
    }
    if (!errors.e.empty()) {
      if (!last_out) fs.settle_time_s = log.t.front();
      else if (*last_out + 1 < errors.e.size()) fs.settle_time_s = log.t[*last_out + 1];
    }
    if (n_last > 0) fs.rms_last5s = {std::sqrt(sq1 / n_last), std::sqrt(sq2 / n_last)};
    fs.chain_depth = depth.at(id);
    std::vector<Eigen::Vector2d> e(errors.e.size());
    for (std::size_t n = 0; n < errors.e.size(); ++n) e[n] = errors.e[n][f];
    const BandStats band = bandStats(log.t, e, band2);
    fs.first_settle_s = band.first_settle_s;
    fs.rms_after_settle = band.rms_after;
    fs.peak_after_settle = band.peak_after;
    if (band.first_settle_s) fs.in_band_fraction = band.in_band_fraction;
    s.followers.push_back(fs);
  }

  // Pairwise distances; a collision episode starts when two bodies overlap.
  s.min_pair_distance_m = std::numeric_limits<double>::infinity();
  const std::size_t nr = log.ids.size();
  std::vector<scenario::BodyConfig> body(nr);
  for (std::size_t i = 0; i < nr; ++i) body[i] = sc.robot(log.ids[i]).body;
  std::vector<char> touching(nr * nr, 0);
  for (const auto& row : log.rows) {
    for (std::size_t i = 0; i < nr; ++i) {
      s.max_abs_v = std::max(s.max_abs_v, std::abs(row[i].v));
      s.max_abs_w = std::max(s.max_abs_w, std::abs(row[i].w));
      for (std::size_t j = i + 1; j < nr; ++j) {
        const double dist = std::hypot(row[i].x - row[j].x, row[i].y - row[j].y);
        s.min_pair_distance_m = std::min(s.min_pair_distance_m, dist);
        const bool now = bodiesOverlap(row[i], body[i], row[j], body[j]);
        if (now && !touching[i * nr + j]) ++s.collisions;
        touching[i * nr + j] = now;
      }
    }
  }
  if (!std::isfinite(s.min_pair_distance_m)) s.min_pair_distance_m = 0.0;
  return s;
}

nlohmann::json toJson(const Summary& s) {
  nlohmann::json j;
  j["scenario"] = s.scenario;
  j["duration_s"] = s.duration_s;
  j["dt_s"] = s.dt_s;
  j["followers"] = nlohmann::json::array();
  for (const auto& f : s.followers) {
    nlohmann::json o;
    o["id"] = f.id;
    o["mode"] = f.mode;
    o["leaders"] = f.leaders;
    o["settle_time_s"] = f.settle_time_s ? nlohmann::json(*f.settle_time_s) : nlohmann::json(nullptr);
    o["rms_last5s"] = {f.rms_last5s[0], f.rms_last5s[1]};
    o["max_abs_v"] = f.max_abs_v;
    o["max_abs_w"] = f.max_abs_w;
    o["peak_abs_e"] = {f.peak_abs_e1, f.peak_abs_e2};
    o["chain_depth"] = f.chain_depth;
    auto opt = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
    o["first_settle_s"] = opt(f.first_settle_s);
    if (f.first_settle_s) {
      o["rms_after_settle"] = {f.rms_after_settle[0], f.rms_after_settle[1]};
      o["peak_after_settle"] = {f.peak_after_settle[0], f.peak_after_settle[1]};
    } else {
      o["rms_after_settle"] = nullptr;
      o["peak_after_settle"] = nullptr;
    }
    o["in_band_fraction"] = opt(f.in_band_fraction);
    j["followers"].push_back(o);
  }
  j["min_pair_distance_m"] = s.min_pair_distance_m;
  j["collisions"] = s.collisions;
  j["max_abs_v"] = s.max_abs_v;
  j["max_abs_w"] = s.max_abs_w;
  return j;
}

std::string formatTable(const Summary& s) {
  std::string out;
  char buf[256];
  // rms_e*: the last 5 s; "after first settle": RMS and in-band fraction from it on.
  std::snprintf(buf, sizeof buf, "%-8s %-4s %-8s %5s %9s %10s %10s %7s %7s %8s %9s %9s %7s\n",
                "follower", "mode", "leaders", "depth", "settle_s", "rms_e1", "rms_e2", "max|v|",
                "max|w|", "first_s", "rms1>set", "rms2>set", "in_band");
  out += buf;
  for (const auto& f : s.followers) {
    std::string leaders;
    for (int l : f.leaders) {
      if (!leaders.empty()) leaders += ',';
      leaders += std::to_string(l);
    }
    char settle[32];
    if (f.settle_time_s) std::snprintf(settle, sizeof settle, "%.2f", *f.settle_time_s);
    else std::snprintf(settle, sizeof settle, "never");
    char first[32], r1[32], r2[32], band[32];
    if (f.first_settle_s) {
      std::snprintf(first, sizeof first, "%.2f", *f.first_settle_s);
      std::snprintf(r1, sizeof r1, "%.4f", f.rms_after_settle[0]);
      std::snprintf(r2, sizeof r2, "%.4f", f.rms_after_settle[1]);
      std::snprintf(band, sizeof band, "%.1f%%", 100.0 * f.in_band_fraction.value_or(0.0));
    } else {
      std::snprintf(first, sizeof first, "never");
      std::snprintf(r1, sizeof r1, "-");
      std::snprintf(r2, sizeof r2, "-");
      std::snprintf(band, sizeof band, "-");
    }
    std::snprintf(buf, sizeof buf, "%-8d %-4s %-8s %5d %9s %10.4f %10.4f %7.3f %7.3f %8s %9s %9s %7s\n",
                  f.id, f.mode.c_str(), leaders.c_str(), f.chain_depth, settle, f.rms_last5s[0],
                  f.rms_last5s[1], f.max_abs_v, f.max_abs_w, first, r1, r2, band);
    out += buf;
  }
  std::snprintf(buf, sizeof buf, "min pair distance %.3f m, collisions %d\n", s.min_pair_distance_m,
                s.collisions);
  out += buf;
  return out;
}

}  // namespace visform::metrics
