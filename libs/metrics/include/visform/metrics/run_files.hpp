#pragma once
// The JSON files of a run folder, written the same way by every program
// (visform-sim, visform-world): run.json (what was run), status.json (how
// far it is), events.json (what happened) and summary.json (the headline
// numbers). One schema, docs/run-folder.md: every key is always present,
// null where it does not apply to the program that wrote it.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "visform/metrics/run_folder.hpp"
#include "visform/metrics/summary.hpp"

namespace visform::metrics {

// run.json.
struct RunInfo {
  std::string tool;      // "visform-sim", "visform-world"
  std::string scenario;  // its name
  std::string scenario_file;
  std::uint64_t seed = 0;
  std::string mode;     // "ideal" (visform-sim), "lockstep", "realtime"
  std::string measure;  // "ideal", "ideal+noise" (visform-sim), "oracle", "vision"
  double dt = 0.0, duration = 0.0;  // [s]
  std::string started_utc;          // ISO 8601; empty: now
  // The world's:
  std::optional<double> camera_period, camera_latency, physics_rate;  // [s], [s], [Hz]
  std::optional<std::string> scheduling;  // lockstep scheduling policy (core/scheduling.hpp)
  std::optional<std::string> note;        // e.g. that measurements are the oracle's
};

enum class RunState { Running, Done, Interrupted, Failed };
std::string toString(RunState s);  // "running", "done", "interrupted", "failed"

// status.json.
struct RunStatus {
  RunState state = RunState::Running;
  double t = 0.0, duration = 0.0;  // sim time reached, to reach [s]
  std::int64_t tick = 0;
  double rtf = 0.0;  // real-time factor so far
  std::vector<int> alive, dead;
  std::size_t events = 0;
  std::optional<std::string> error;  // why a failed run failed
};

// One entry of events.json.
struct RunEvent {
  double t = 0.0;  // sim time [s]
  // world: "collision", "collision_end", "dead", "revived";
  // visform-sim: "status" (a follower law's status changed, detail the new one);
  // both (the launcher for the world): "safety_start", "safety_end" (a
  // follower's safety filter began / stopped changing its law's command;
  // robots: the follower, then the closest robot).
  std::string kind;
  std::vector<int> robots;
  std::string detail;
};

// What summary.json adds to Summary: how the run went.
struct RunOutcome {
  std::size_t events = 0;  // entries of events.json
  double wall_time_s = 0.0;
  std::optional<double> interrupted_at_s;  // sim time a stop request ended the run at
  struct Frames {
    std::int64_t whole = 0, windowed = 0;  // frames drawn whole / in their vision's window
    std::int64_t dropped = 0;              // realtime camera ticks skipped: renderer busy
  };
  std::optional<Frames> frames;  // runs that draw camera frames
  // summary.json's "safety" (safetySummary); unset: null (the world alone:
  // the interventions are in the controllers' logs, merged by the launcher).
  std::optional<nlohmann::json> safety;
};

// summary.json's "safety": {"enabled", "distance", "interventions" (all
// followers'), "robots": [{"id", "interventions", "duration_s"}] per follower},
// from the events safety_start / safety_end (robots[0] the follower); an
// intervention still under way at end_t ends there.
nlohmann::json safetySummary(const scenario::Scenario& sc, const std::vector<RunEvent>& events,
                             double end_t);
// Its line for the terminal: "safety interventions 0" or "safety interventions
// 3: robot2 2 (1.20 s), robot5 1 (0.40 s)"; "safety off" when disabled.
std::string formatSafety(const nlohmann::json& safety);

nlohmann::json runJson(const RunInfo& info);
nlohmann::json statusJson(const RunStatus& status);
nlohmann::json eventsJson(const std::vector<RunEvent>& events);
// Summary's keys (toJson), the run's tool, mode and measure, and the outcome.
nlohmann::json summaryJson(const RunInfo& info, const Summary& summary, const RunOutcome& outcome);

// A run folder being written: creates it (makeRunFolder) and writes
// run.json at once.
class RunFolder {
 public:
  RunFolder(const std::string& requested, RunInfo info);
  const std::string& dir() const { return dir_; }
  std::string file(const std::string& name) const;  // dir/name
  const RunInfo& info() const { return info_; }

  // Replaced atomically: a reader never sees half a file.
  void writeStatus(const RunStatus& status) const;
  void writeEvents(const std::vector<RunEvent>& events) const;
  void writeSummary(const Summary& summary, const RunOutcome& outcome) const;

 private:
  void write(const std::string& name, const nlohmann::json& j, int indent) const;
  std::string dir_;
  RunInfo info_;
};

}  // namespace visform::metrics
