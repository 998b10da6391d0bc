#include "visform/scenario/faults.hpp"

#include <algorithm>
#include <cmath>

#include "faults_reader.hpp"
#include "visform/scenario/scenario.hpp"

namespace visform::scenario {

namespace {

struct ActionName {
  FaultAction action;
  const char* name;
};
constexpr ActionName kActions[] = {
    {FaultAction::Kill, "kill"},     {FaultAction::Stop, "stop"},   {FaultAction::Start, "start"},
    {FaultAction::Restart, "restart"}, {FaultAction::Pause, "pause"}, {FaultAction::Resume, "resume"},
    {FaultAction::Blind, "blind"},   {FaultAction::Drop, "drop"},
};

bool isCameraName(const std::string& n) {
  return n.size() > 7 && n.compare(n.size() - 7, 7, "/camera") == 0;
}

}  // namespace

std::string toString(FaultAction a) {
  for (const auto& n : kActions)
    if (n.action == a) return n.name;
  return "?";
}

std::optional<FaultAction> faultActionFromString(const std::string& s) {
  for (const auto& n : kActions)
    if (s == n.name) return n.action;
  return std::nullopt;
}

bool isCameraAction(FaultAction a) { return a == FaultAction::Blind || a == FaultAction::Drop; }
bool isProcessAction(FaultAction a) { return !isCameraAction(a); }

std::string toString(RestartWhen w) {
  switch (w) {
    case RestartWhen::Never: return "no";
    case RestartWhen::OnFailure: return "on-failure";
    case RestartWhen::Always: return "always";
  }
  return "?";
}

bool matchTarget(const std::string& pattern, const std::string& name) {
  // Iterative glob with backtracking to the last '*'.
  std::size_t p = 0, n = 0, star = std::string::npos, mark = 0;
  while (n < name.size()) {
    if (p < pattern.size() && (pattern[p] == '?' || pattern[p] == name[n])) {
      ++p;
      ++n;
    } else if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      mark = n;
    } else if (star != std::string::npos) {
      p = star + 1;
      n = ++mark;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

std::vector<std::string> faultTargets(const Scenario& sc) {
  std::vector<std::string> out{"world", "audit"};
  for (const auto& r : sc.robots) {
    out.push_back(r.name() + "/controller");
    if (r.follow && !r.follow->leaders.empty()) {
      out.push_back(r.name() + "/vision");
      out.push_back(r.name() + "/camera");
    }
  }
  return out;
}

std::vector<std::string> targetsFor(FaultAction a, const std::string& pattern,
                                    const std::vector<std::string>& names) {
  std::vector<std::string> out;
  for (const auto& n : names) {
    if (isCameraName(n) != isCameraAction(a)) continue;
    // The world is ended, never started or paused: it owns the clock.
    if (n == "world" && a != FaultAction::Kill && a != FaultAction::Stop) continue;
    if (matchTarget(pattern, n)) out.push_back(n);
  }
  return out;
}

std::vector<Fault> expandFaults(const std::vector<FaultEntry>& entries,
                                const std::vector<std::string>& names, const core::Rng& rng,
                                std::int64_t dt_ns, std::int64_t end_ns) {
  struct Timed {
    Fault fault;
    std::size_t order;
  };
  std::vector<Timed> all;
  const auto tick = [&](double t) {
    const auto n = static_cast<std::int64_t>(std::ceil(t * 1e9 / static_cast<double>(dt_ns) - 1e-9));
    return std::max<std::int64_t>(0, n) * dt_ns;
  };
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const FaultEntry& e = entries[i];
    const auto targets = targetsFor(e.action, e.target, names);
    const auto add = [&](double t, const std::string& target) {
      const std::int64_t at = tick(t);
      if (at >= end_ns) return;
      all.push_back({{at, target, e.action, e.duration, e.fraction,
                      "faults line " + std::to_string(e.line)},
                     all.size()});
    };
    if (e.at) {
      for (const auto& t : targets) add(*e.at, t);
      continue;
    }
    core::Rng r = rng.fork(i);
    const double until = std::min(e.until, static_cast<double>(end_ns) * 1e-9);
    for (std::int64_t k = 0;; ++k) {
      const double nominal = e.from + static_cast<double>(k) * e.every;
      if (nominal > until) break;
      const double t = std::clamp(nominal + (e.jitter > 0 ? r.uniform(-e.jitter, e.jitter) : 0.0),
                                  e.from, until);
      if (targets.empty()) continue;
      if (e.pick == Pick::All)
        for (const auto& n : targets) add(t, n);
      else
        add(t, targets[static_cast<std::size_t>(r.uniformInt(0, static_cast<int>(targets.size()) - 1))]);
    }
  }
  std::stable_sort(all.begin(), all.end(), [](const Timed& a, const Timed& b) {
    return a.fault.at_ns != b.fault.at_ns ? a.fault.at_ns < b.fault.at_ns : a.order < b.order;
  });
  std::vector<Fault> out;
  for (auto& t : all) out.push_back(std::move(t.fault));
  return out;
}

namespace detail {

namespace {

FaultEntry readEntry(MapReader& m, const Scenario& sc, const std::vector<std::string>& names) {
  FaultEntry e;
  e.line = m.line();
  if (!m.has("action"))
    m.fail("action", "missing (required): kill, stop, start, restart, pause, resume, blind or drop");
  const std::string action = m.choice(
      "action", "", {"kill", "stop", "start", "restart", "pause", "resume", "blind", "drop"});
  e.action = *faultActionFromString(action);
  e.target = m.text("target", "");
  if (e.target.empty()) m.fail("target", "missing (required): a process (robot2/vision) or a pattern (robot*/vision)");
  const double duration_s = sc.time.duration;
  if (m.has("at") == m.has("every"))
    m.failHere("needs exactly one of 'at' (once) or 'every' (repeated)");
  if (m.has("at")) {
    e.at = m.number("at");
    if (*e.at < 0) m.fail("at", "must be >= 0 (simulation time, s)");
    if (*e.at >= duration_s)
      m.fail("at", "is not before the run's end (time.duration " + std::to_string(duration_s) + " s)");
    for (const char* k : {"jitter", "from", "until", "pick"})
      if (m.has(k)) m.fail(k, "only with 'every'");
  } else {
    e.every = m.positive("every", 1.0);
    e.jitter = m.nonNegative("jitter", 0.0);
    if (e.jitter >= e.every) m.fail("jitter", "must be less than 'every'");
    e.from = m.nonNegative("from", 0.0);
    e.until = m.number("until", duration_s);
    if (e.until <= e.from) m.fail("until", "must be after 'from'");
    if (e.every / (e.until - e.from) < 1e-6)
      m.fail("every", "asks for more than a million faults");
    e.pick = m.choice("pick", "one", {"one", "all"}) == "all" ? Pick::All : Pick::One;
  }
  const bool needs_duration = e.action == FaultAction::Pause || isCameraAction(e.action);
  if (needs_duration) {
    if (!m.has("duration")) m.fail("duration", "missing (required for " + action + "): seconds");
    e.duration = m.positive("duration", 1.0);
  } else if (m.has("duration")) {
    m.fail("duration", "only for pause, blind and drop");
  }
  if (e.action == FaultAction::Drop) {
    e.fraction = m.number("fraction", 1.0);
    if (!(e.fraction > 0 && e.fraction <= 1)) m.fail("fraction", "must be in (0, 1]");
  } else if (m.has("fraction")) {
    m.fail("fraction", "only for drop");
  }
  if (targetsFor(e.action, e.target, names).empty()) {
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    m.fail("target", "'" + e.target + "' matches nothing " + action +
                         (isCameraAction(e.action) ? " applies to (cameras are robot<k>/camera)"
                                                   : " applies to") +
                         " in this scenario (has: " + known + ")");
  }
  m.finish();
  return e;
}

}  // namespace

FaultSchedule readFaultSchedule(MapReader& top, const Scenario& sc) {
  FaultSchedule out;
  const auto names = faultTargets(sc);
  if (top.has("faults")) {
    const YAML::Node list = top.raw("faults");
    if (!list.IsSequence()) top.fail("faults", "expected a list of faults");
    for (std::size_t i = 0; i < list.size(); ++i) {
      MapReader m(list[i], "faults[" + std::to_string(i) + "]", &top.file());
      out.entries.push_back(readEntry(m, sc, names));
    }
  }
  if (top.has("restart")) {
    const YAML::Node map = top.raw("restart");
    MapReader all(map, "restart", &top.file());
    for (const auto& kv : map) {
      const std::string pattern = kv.first.Scalar();
      MapReader m = all.map(pattern);
      RestartPolicy p;
      p.pattern = pattern;
      p.line = m.line();
      const std::string when = m.choice("policy", "on-failure", {"no", "on-failure", "always"});
      p.when = when == "no" ? RestartWhen::Never
               : when == "always" ? RestartWhen::Always
                                  : RestartWhen::OnFailure;
      p.delay = m.nonNegative("delay", p.delay);
      p.max = m.integer("max", p.max);
      if (p.max < 0) m.fail("max", "must be >= 0 (0: no limit)");
      m.finish();
      if (targetsFor(FaultAction::Start, pattern, names).empty())
        all.fail(pattern, "matches no process that can be started in this scenario");
      out.restart.push_back(std::move(p));
    }
    all.finish();
  }
  return out;
}

}  // namespace detail

}  // namespace visform::scenario
