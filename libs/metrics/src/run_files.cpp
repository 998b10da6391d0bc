#include "visform/metrics/run_files.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>

#include "visform/core/atomic_file.hpp"
#include "visform/core/error.hpp"

namespace visform::metrics {

namespace fs = std::filesystem;

namespace {

template <typename T>
nlohmann::json orNull(const std::optional<T>& x) {
  return x ? nlohmann::json(*x) : nlohmann::json(nullptr);
}

std::string utcNow() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&t, &utc);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buf;
}

}  // namespace

std::string toString(RunState s) {
  switch (s) {
    case RunState::Running: return "running";
    case RunState::Done: return "done";
    case RunState::Interrupted: return "interrupted";
    case RunState::Failed: return "failed";
  }
  return "unknown";
}

nlohmann::json runJson(const RunInfo& i) {
  return {{"tool", i.tool},
          {"scenario", i.scenario},
          {"scenario_file", i.scenario_file},
          {"seed", i.seed},
          {"mode", i.mode},
          {"measure", i.measure},
          {"dt", i.dt},
          {"duration", i.duration},
          {"started_utc", i.started_utc.empty() ? utcNow() : i.started_utc},
          {"camera_period", orNull(i.camera_period)},
          {"camera_latency", orNull(i.camera_latency)},
          {"physics_rate", orNull(i.physics_rate)},
          {"scheduling", orNull(i.scheduling)},
          {"note", orNull(i.note)}};
}

nlohmann::json statusJson(const RunStatus& s) {
  return {{"state", toString(s.state)},
          {"t", s.t},
          {"duration", s.duration},
          {"tick", s.tick},
          {"rtf", s.rtf},
          {"alive", s.alive},
          {"dead", s.dead},
          {"events", s.events},
          {"error", orNull(s.error)}};
}

nlohmann::json eventsJson(const std::vector<RunEvent>& events) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& e : events)
    list.push_back({{"t", e.t}, {"kind", e.kind}, {"robots", e.robots}, {"detail", e.detail}});
  return {{"events", list}};
}

nlohmann::json summaryJson(const RunInfo& info, const Summary& summary, const RunOutcome& o) {
  nlohmann::json j = toJson(summary);
  j["tool"] = info.tool;
  j["mode"] = info.mode;
  j["measure"] = info.measure;
  j["events"] = o.events;
  j["wall_time_s"] = o.wall_time_s;
  j["real_time_factor"] =
      o.wall_time_s > 0 ? nlohmann::json(summary.duration_s / o.wall_time_s) : nlohmann::json(nullptr);
  j["interrupted_at_s"] = orNull(o.interrupted_at_s);
  const auto frames = [&](std::int64_t RunOutcome::Frames::*field) {
    return o.frames ? nlohmann::json((*o.frames).*field) : nlohmann::json(nullptr);
  };
  j["frames_whole"] = frames(&RunOutcome::Frames::whole);
  j["frames_windowed"] = frames(&RunOutcome::Frames::windowed);
  j["camera_ticks_dropped"] = frames(&RunOutcome::Frames::dropped);
  j["safety"] = o.safety ? *o.safety : nlohmann::json(nullptr);
  return j;
}

nlohmann::json safetySummary(const scenario::Scenario& sc, const std::vector<RunEvent>& events,
                             double end_t) {
  struct Count {
    int n = 0;
    double total = 0.0;
    std::optional<double> since;
  };
  std::map<int, Count> counts;
  for (int id : sc.followers()) counts[id] = {};
  for (const auto& e : events) {
    if (e.robots.empty() || (e.kind != "safety_start" && e.kind != "safety_end")) continue;
    Count& c = counts[e.robots.front()];
    if (e.kind == "safety_start" && !c.since) {
      c.since = e.t;
      ++c.n;
    } else if (e.kind == "safety_end" && c.since) {
      c.total += e.t - *c.since;
      c.since.reset();
    }
  }
  nlohmann::json robots = nlohmann::json::array();
  int total = 0;
  for (auto& [id, c] : counts) {
    if (c.since) c.total += std::max(0.0, end_t - *c.since);
    robots.push_back({{"id", id}, {"interventions", c.n}, {"duration_s", c.total}});
    total += c.n;
  }
  return {{"enabled", sc.safety.enabled},
          {"distance", sc.safety.distance},
          {"interventions", total},
          {"robots", robots}};
}

std::string formatSafety(const nlohmann::json& safety) {
  if (!safety.value("enabled", false)) return "safety off\n";
  std::string out = "safety interventions " + std::to_string(safety.value("interventions", 0));
  const char* sep = ": ";
  for (const auto& r : safety.at("robots")) {
    const int n = r.value("interventions", 0);
    if (n == 0) continue;
    char buf[96];
    std::snprintf(buf, sizeof buf, "%srobot%d %d (%.2f s)", sep, r.value("id", 0), n,
                  r.value("duration_s", 0.0));
    out += buf;
    sep = ", ";
  }
  return out + "\n";
}

RunFolder::RunFolder(const std::string& requested, RunInfo info)
    : dir_(makeRunFolder(requested, info.scenario)), info_(std::move(info)) {
  if (info_.started_utc.empty()) info_.started_utc = utcNow();
  write("run.json", runJson(info_), 2);
}

std::string RunFolder::file(const std::string& name) const { return (fs::path(dir_) / name).string(); }

void RunFolder::write(const std::string& name, const nlohmann::json& j, int indent) const {
  core::writeFileAtomically((fs::path(dir_) / name).string(),
                            [&](std::ostream& f) { f << j.dump(indent) << '\n'; });
}

void RunFolder::writeStatus(const RunStatus& status) const {
  write("status.json", statusJson(status), -1);
}

void RunFolder::writeEvents(const std::vector<RunEvent>& events) const {
  write("events.json", eventsJson(events), 2);
}

void RunFolder::writeSummary(const Summary& summary, const RunOutcome& outcome) const {
  write("summary.json", summaryJson(info_, summary, outcome), 2);
}

}  // namespace visform::metrics
