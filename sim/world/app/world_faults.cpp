// WorldApp's part of fault campaigns (docs/architecture.md §3, "Faults"):
// the plan says what is due at a tick, camera faults are the world's own,
// process faults go to the launcher through the fault link, and in lockstep
// the tick is held until the launcher answered (and, for a start, until the
// new process matched), so every run of a scenario puts them on the same tick.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "world_app.hpp"

namespace visform::world {

using Clock = std::chrono::steady_clock;
using scenario::Fault;
using scenario::FaultAction;

namespace {

constexpr std::chrono::milliseconds kAnswerWait{30'000};  // a stop may take the launcher's grace
constexpr std::chrono::milliseconds kRejoinWait{8'000};
constexpr int kRejoinTries = 3;

// Divided, not multiplied by 1e-9: 5.72 s prints as 5.72, not 5.720000000000001.
double seconds(std::int64_t ns) { return static_cast<double>(ns) / 1e9; }

std::string serviceOf(const std::string& target) {
  const auto slash = target.find('/');
  return slash == std::string::npos ? "" : target.substr(slash + 1);
}

nlohmann::json describeFault(const Fault& f) {
  nlohmann::json j{{"t", seconds(f.at_ns)}, {"kind", "fault"}, {"action", toString(f.action)},
                   {"target", f.target}, {"origin", f.origin}};
  if (f.action == FaultAction::Pause || isCameraAction(f.action)) j["duration"] = f.duration;
  if (f.action == FaultAction::Drop) j["fraction"] = f.fraction;
  return j;
}

}  // namespace

RobotIo* WorldApp::io(int id) {
  for (auto& r : robots_)
    if (r->id == id) return r.get();
  return nullptr;
}

void WorldApp::applyFaults(std::int64_t stamp_ns) {
  for (const auto& m : fault_link_.poll()) fromLauncher(m, stamp_ns);
  for (const Fault& f : faults_.takeDue(stamp_ns)) execute(f, stamp_ns);
}

void WorldApp::fromLauncher(const nlohmann::json& m, std::int64_t stamp_ns) {
  const std::string type = m.value("type", "");
  const double t = seconds(stamp_ns);
  if (type == "ack") {  // realtime: a fault sent earlier
    const auto it = faults_in_flight_.find(m.value("seq", -1));
    if (it == faults_in_flight_.end()) return;
    processDone(it->second, m, stamp_ns);
    faults_in_flight_.erase(it);
  } else if (type == "exited") {
    // A process ended outside the schedule (a crash, `kill -9` by hand).
    const std::string target = m.value("target", "");
    const bool failure = m.value("failure", true);
    nlohmann::json line = m;
    line["t"] = t;
    line.erase("type");
    if (m.value("by", "") == "swarm kill") {
      // `swarm kill` signals the process itself: the same line as a kill
      // the world asked for, at the tick the world is at (by nature).
      Fault f;
      f.at_ns = stamp_ns;
      f.target = target;
      f.action = FaultAction::Kill;
      f.origin = "swarm kill";
      line = describeFault(f);
      line["result"] = "done";
      line["pid_before"] = m.value("pid", nlohmann::json());
      line["pid_after"] = nullptr;
    } else {
      line["kind"] = "exited";
    }
    fault_link_.record(line);
    if (const auto next = faults_.ended(target, failure, stamp_ns))
      fault_link_.record({{"t", t}, {"kind", "restart_scheduled"}, {"target", target},
                          {"at", seconds(next->at_ns)}, {"origin", next->origin}});
  } else if (type == "inject") {
    const auto action = scenario::faultActionFromString(m.value("action", ""));
    const std::string pattern = m.value("target", "");
    const auto targets =
        action ? scenario::targetsFor(*action, pattern, faults_.names()) : std::vector<std::string>{};
    if (targets.empty()) {
      fault_link_.record({{"t", t}, {"kind", "rejected"}, {"request", m},
                          {"detail", "no target of this action matches"}});
      return;
    }
    for (const auto& target : targets) {
      Fault f;
      f.at_ns = stamp_ns;
      f.target = target;
      f.action = *action;
      f.duration = m.value("duration", 0.0);
      f.fraction = m.value("fraction", 1.0);
      f.origin = "swarm " + toString(*action);
      faults_.inject(f);
    }
  } else if (type == "chaos") {
    scenario::FaultEntry e;
    const double rate = m.value("rate", 1.0);
    e.every = 1.0 / rate;
    e.jitter = 0.45 / rate;
    e.until = m.value("duration", 60.0);
    e.target = m.value("targets", "robot*/*");
    e.action = FaultAction::Kill;
    scenario::RestartPolicy p;
    p.pattern = e.target;
    p.delay = m.value("restart_delay", 0.5);
    p.max = 0;
    const int n = faults_.addCampaign(e, m.value("seed", std::uint64_t{1}), stamp_ns, p);
    nlohmann::json line = m;
    line["t"] = t;
    line["kind"] = "chaos";
    line["faults"] = n;
    line.erase("type");
    fault_link_.record(line);
  } else if (!type.empty()) {  // resumed, mode: what the launcher saw, at this tick
    nlohmann::json line = m;
    if (!line.contains("t")) line["t"] = t;  // a mode change carries its controller's time
    line["kind"] = type;
    line.erase("type");
    fault_link_.record(line);
  }
}

void WorldApp::execute(const Fault& f, std::int64_t stamp_ns) {
  nlohmann::json line = describeFault(f);
  if (isCameraAction(f.action)) {
    faults_.beginCamera(f);
    line["result"] = "applied";
    fault_link_.record(line);
    log("fault: " + toString(f.action) + " " + f.target + " for " + std::to_string(f.duration) + " s");
    return;
  }
  if (!fault_link_.connected()) {
    line["result"] = "skipped";
    line["detail"] = "no launcher to carry it out (visform-world --fault-fds; deploy/swarm up)";
    fault_link_.record(line);
    return;
  }
  log("fault: " + toString(f.action) + " " + f.target + " at t=" + std::to_string(seconds(stamp_ns)));
  nlohmann::json req{{"type", "fault"},          {"t", seconds(stamp_ns)}, {"action", toString(f.action)},
                     {"target", f.target},       {"duration", f.duration}};
  if (f.target == "world") {  // no answer will come: the log line goes first
    line["result"] = "requested";
    fault_link_.record(line);
    fault_link_.send(req);
    const auto until = Clock::now() + kAnswerWait;
    while (Clock::now() < until && !shutdown_.requested())
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    return;
  }
  const auto id = robotOf(f.target);
  RobotIo* r = id ? io(*id) : nullptr;
  const bool starts = f.action == FaultAction::Start || f.action == FaultAction::Restart;
  const std::vector<int> before = r && starts ? r->matchTotals(serviceOf(f.target)) : std::vector<int>{};
  if (!opt_.lockstep) {
    faults_in_flight_[fault_link_.send(req)] = f;
    return;
  }
  const auto ack = fault_link_.request(req, kAnswerWait);
  processDone(f, ack.value_or(nlohmann::json{{"ok", false}, {"detail", "no answer from the launcher"}}),
              stamp_ns);
  if (starts && r && ack && ack->value("ok", false)) awaitRejoin(f, before, stamp_ns);
}

void WorldApp::processDone(const Fault& f, const nlohmann::json& ack, std::int64_t stamp_ns) {
  nlohmann::json line = describeFault(f);
  line["t"] = seconds(stamp_ns);
  line["result"] = ack.value("ok", false) ? "done" : "failed";
  for (const char* k : {"pid_before", "pid_after", "detail"})
    if (ack.contains(k)) line[k] = ack[k];
  fault_link_.record(line);
  if (!ack.value("ok", false)) return;
  if (f.action == FaultAction::Kill || f.action == FaultAction::Stop)
    if (const auto next = faults_.ended(f.target, f.action == FaultAction::Kill, stamp_ns))
      fault_link_.record({{"t", seconds(stamp_ns)}, {"kind", "restart_scheduled"}, {"target", f.target},
                          {"at", seconds(next->at_ns)}, {"origin", next->origin}});
}

void WorldApp::awaitRejoin(const Fault& f, const std::vector<int>& before, std::int64_t stamp_ns) {
  // Lockstep: the tick waits until the new process matched every endpoint of
  // its service (a fresh participant adds a match to each), then the robot
  // is alive from this tick on: the same tick on every run.
  // A process that has not matched within kRejoinWait is started once more
  // (seen now and then: a new participant whose endpoints never reach the
  // world), at most kRejoinTries times.
  RobotIo& r = *io(*robotOf(f.target));
  const std::string service = serviceOf(f.target);
  bool matched = false;
  std::vector<int> totals = before;
  for (int attempt = 1; attempt <= kRejoinTries && !matched && !shutdown_.requested(); ++attempt) {
    const auto start = Clock::now();
    const auto deadline = start + std::min(kRejoinWait, std::chrono::milliseconds(std::llround(
                                                            opt_.startup_timeout * 1e3)));
    while (!shutdown_.requested() && Clock::now() < deadline) {
      const auto now_totals = r.matchTotals(service);
      matched = now_totals.size() == totals.size() &&
                std::equal(now_totals.begin(), now_totals.end(), totals.begin(),
                           [](int a, int b) { return a > b; });
      if (matched) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    const double waited = std::chrono::duration<double>(Clock::now() - start).count();
    nlohmann::json line{{"t", seconds(stamp_ns)}, {"kind", matched ? "matched" : "not_matched"},
                        {"target", f.target}, {"wait_s", waited}};
    if (!matched) line["match_totals"] = {{"before", totals}, {"now", r.matchTotals(service)}};
    fault_link_.record(line);
    if (matched || attempt == kRejoinTries) break;
    log("world: " + f.target + " did not match again within " + std::to_string(waited) +
        " s of its start: restarting it");
    totals = r.matchTotals(service);
    nlohmann::json req{{"type", "fault"}, {"t", seconds(stamp_ns)}, {"action", "restart"},
                       {"target", f.target}, {"duration", 0.0}};
    Fault again = f;
    again.action = FaultAction::Restart;
    again.origin = "rejoin retry " + std::to_string(attempt);
    const auto ack = fault_link_.request(req, kAnswerWait);
    processDone(again, ack.value_or(nlohmann::json{{"ok", false}}), stamp_ns);
    if (!ack || !ack->value("ok", false)) break;
  }
  if (!matched) return;
  // Matched on our side is not yet matched on the peer's: a beat, as at start-up.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  // From here the tick is also held for the new process's first answer
  // (WorldCore::rejoin): gatherLockstep records a rejoin_timeout when it never comes.
  core_.rejoin(r.id, service, f.target + " started again and matched");
  drainEvents();
}

std::vector<std::string> WorldApp::staleRestarts(std::map<std::string, std::vector<int>>& fresh) {
  std::vector<std::string> out;
  for (auto it = fresh.begin(); it != fresh.end();) {
    const auto now_totals = io(*robotOf(it->first))->matchTotals(serviceOf(it->first));
    const bool matched = now_totals.size() == it->second.size() &&
                         std::equal(now_totals.begin(), now_totals.end(), it->second.begin(),
                                    [](int a, int b) { return a > b; });
    if (matched) {
      it = fresh.erase(it);
    } else {
      out.push_back(it->first);
      ++it;
    }
  }
  return out;
}

int WorldApp::restartUnmatched(const std::vector<std::string>& targets, std::map<std::string, int>& tries,
                               std::map<std::string, std::vector<int>>& fresh) {
  // Seen with DDS Security at 15 robots (Fast DDS 2.9): a service whose
  // handshake with some peer stalled never matches; with a fresh participant
  // it goes through the handshakes anew (docs/security.md). Before the first
  // tick: nothing of the run's outcome depends on it.
  int n = 0;
  for (const auto& target : targets) {
    int& k = tries[target];
    if (k >= kRejoinTries) continue;
    ++k;
    log("world: " + target + " has not matched within " + std::to_string(std::lround(opt_.startup_stall)) +
        " s of the last start-up progress: restarting it (" + std::to_string(k) + " of " +
        std::to_string(kRejoinTries) + ")");
    fault_link_.record({{"t", 0.0}, {"kind", "not_matched"}, {"target", target}, {"phase", "start-up"}});
    // The process it replaces was killed without a goodbye: its endpoints stay
    // matched here until its lease runs out, so "matched" must mean the new one.
    if (const auto id = robotOf(target); id && io(*id) != nullptr) fresh[target] = io(*id)->matchTotals(serviceOf(target));
    Fault f;
    f.action = FaultAction::Restart;
    f.target = target;
    f.origin = "start-up retry " + std::to_string(k);
    // The launcher answers once it has started every process (its fault loop starts then).
    const auto wait = std::max(kAnswerWait, std::chrono::milliseconds(std::llround(opt_.startup_timeout * 1e3)));
    const auto ack = fault_link_.request({{"type", "fault"}, {"t", 0.0}, {"action", "restart"},
                                          {"target", target}, {"duration", 0.0}},
                                         wait);
    processDone(f, ack.value_or(nlohmann::json{{"ok", false}, {"detail", "no answer from the launcher"}}), 0);
    if (ack && ack->value("ok", false)) ++n;
    // One newcomer's handshakes at a time, as the launcher starts them (security.START_GAP_S).
    std::this_thread::sleep_for(std::chrono::seconds(1));
  }
  return n;
}

}  // namespace visform::world
