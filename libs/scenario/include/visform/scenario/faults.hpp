#pragma once
// A scenario's fault schedule (`faults:`) and supervision policy
// (`restart:`), and the concrete faults a schedule expands to: one action on
// one process (or camera) at one simulation time. The world owns the
// schedule and acts on it in sim time (docs/architecture.md §3, "Faults");
// random entries draw from the scenario's seeded generator, so the same
// scenario and seed give the same faults on every run.

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "visform/core/rng.hpp"

namespace visform::scenario {

struct Scenario;

// What a fault does. Process actions go to the launcher; camera actions
// (Blind, Drop) are the world's own. New kinds (network faults) extend this
// enum, faultActionFromString and isProcessAction/isCameraAction.
enum class FaultAction { Kill, Stop, Start, Restart, Pause, Resume, Blind, Drop };
std::string toString(FaultAction a);
std::optional<FaultAction> faultActionFromString(const std::string& s);
bool isCameraAction(FaultAction a);
bool isProcessAction(FaultAction a);

enum class Pick { One, All };

// One entry of `faults:`: either once (`at`) or repeated (`every`, with
// `jitter`, between `from` and `until`, on `pick` one or all of the
// processes its target pattern matches).
struct FaultEntry {
  std::optional<double> at;  // [s] sim time, once
  double every = 0.0;        // [s] > 0 for a repeated entry
  double jitter = 0.0;       // [s] each occurrence moved by U(-jitter, +jitter)
  double from = 0.0, until = std::numeric_limits<double>::infinity();  // [s]
  Pick pick = Pick::One;
  std::string target;  // a process name or a pattern with * and ?
  FaultAction action = FaultAction::Kill;
  double duration = 0.0;  // [s] pause (wall), blind and drop (sim)
  double fraction = 1.0;  // drop: share of frames lost
  int line = 0;
};

enum class RestartWhen { Never, OnFailure, Always };
std::string toString(RestartWhen w);

// One entry of `restart:`: processes matching `pattern` are started again
// `delay` s (sim) after they ended: on-failure after SIGKILL, a crash or a
// non-zero exit; always also after a stop. At most `max` times (0: no limit).
struct RestartPolicy {
  std::string pattern;
  RestartWhen when = RestartWhen::OnFailure;
  double delay = 0.5;
  int max = 3;
  int line = 0;
};

struct FaultSchedule {
  std::vector<FaultEntry> entries;
  std::vector<RestartPolicy> restart;
  bool empty() const { return entries.empty() && restart.empty(); }
};

// A concrete fault: one action on one target at one control tick.
struct Fault {
  std::int64_t at_ns = 0;  // the first tick whose clock passes `at`
  std::string target;
  FaultAction action = FaultAction::Kill;
  double duration = 0.0, fraction = 1.0;
  std::string origin;  // "faults line 12", "restart policy", "swarm chaos", ...
};

// Shell-style match: * any run of characters, ? one character.
bool matchTarget(const std::string& pattern, const std::string& name);

// The names faults may target in a scenario: world, audit, robot<k>/controller
// for every robot, robot<k>/vision and robot<k>/camera for every robot with
// leaders (a formation leader has neither).
std::vector<std::string> faultTargets(const Scenario& sc);

// The processes or cameras an action may target among `names`.
std::vector<std::string> targetsFor(FaultAction a, const std::string& pattern,
                                    const std::vector<std::string>& names);

// Expands every entry into concrete faults within [0, end_ns), in time order
// (ties: the schedule's order). Entry i's random draws come from rng.fork(i).
std::vector<Fault> expandFaults(const std::vector<FaultEntry>& entries,
                                const std::vector<std::string>& names, const core::Rng& rng,
                                std::int64_t dt_ns, std::int64_t end_ns);

}  // namespace visform::scenario
