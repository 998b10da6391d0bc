#include "visform/world/fault_plan.hpp"

#include <algorithm>
#include <cmath>

namespace visform::world {

using scenario::Fault;
using scenario::FaultAction;

std::optional<int> robotOf(const std::string& target) {
  if (target.rfind("robot", 0) != 0) return std::nullopt;
  const auto slash = target.find('/');
  const std::string digits = target.substr(5, slash == std::string::npos ? std::string::npos : slash - 5);
  if (digits.empty() || digits.size() > 6 ||
      !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return std::nullopt;
  return std::stoi(digits);
}

FaultPlan::FaultPlan(const scenario::FaultSchedule& schedule, std::vector<std::string> names,
                     const core::Rng& rng, std::int64_t dt_ns, std::int64_t end_ns)
    : names_(std::move(names)),
      rng_(rng),
      dt_ns_(dt_ns),
      end_ns_(end_ns),
      pending_(scenario::expandFaults(schedule.entries, names_, rng.fork(0), dt_ns, end_ns)),
      policies_(schedule.restart) {}

std::vector<Fault> FaultPlan::takeDue(std::int64_t stamp_ns) {
  std::vector<Fault> out;
  auto it = pending_.begin();
  while (it != pending_.end() && it->at_ns <= stamp_ns) ++it;
  out.assign(std::make_move_iterator(pending_.begin()), std::make_move_iterator(it));
  pending_.erase(pending_.begin(), it);
  return out;
}

void FaultPlan::inject(Fault f) {
  const auto at = std::upper_bound(pending_.begin(), pending_.end(), f.at_ns,
                                   [](std::int64_t t, const Fault& g) { return t < g.at_ns; });
  pending_.insert(at, std::move(f));
}

int FaultPlan::addCampaign(scenario::FaultEntry entry, std::uint64_t seed, std::int64_t now_ns,
                           const scenario::RestartPolicy& policy) {
  const double now_s = static_cast<double>(now_ns) * 1e-9;
  entry.from += now_s;
  entry.until += now_s;
  const auto faults = scenario::expandFaults({entry}, names_, core::Rng(seed), dt_ns_, end_ns_);
  for (Fault f : faults) {
    f.at_ns = std::max(f.at_ns, now_ns);
    f.origin = "swarm chaos";
    inject(std::move(f));
  }
  campaign_policies_.push_back(policy);
  return static_cast<int>(faults.size());
}

const scenario::RestartPolicy* FaultPlan::policyFor(const std::string& name) const {
  for (const auto* list : {&policies_, &campaign_policies_})
    for (const auto& p : *list)
      if (scenario::matchTarget(p.pattern, name)) return &p;
  return nullptr;
}

std::optional<Fault> FaultPlan::ended(const std::string& name, bool failure, std::int64_t now_ns) {
  const scenario::RestartPolicy* p = policyFor(name);
  if (p == nullptr || p->when == scenario::RestartWhen::Never) return std::nullopt;
  if (!failure && p->when != scenario::RestartWhen::Always) return std::nullopt;
  int& n = restarts_[name];
  if (p->max > 0 && n >= p->max) return std::nullopt;
  ++n;
  Fault f;
  const auto delay = static_cast<std::int64_t>(std::ceil(p->delay * 1e9 / static_cast<double>(dt_ns_) - 1e-9));
  f.at_ns = now_ns + std::max<std::int64_t>(delay, 1) * dt_ns_;
  f.target = name;
  f.action = FaultAction::Start;
  f.origin = "restart policy '" + p->pattern + "' (" + std::to_string(n) +
             (p->max > 0 ? " of " + std::to_string(p->max) : "") + ")";
  inject(f);
  return f;
}

void FaultPlan::beginCamera(const Fault& f) {
  const auto id = robotOf(f.target);
  if (!id) return;
  const auto span = static_cast<std::int64_t>(std::llround(f.duration * 1e9));
  cameras_[*id].push_back({f.action, f.at_ns, f.at_ns + span, f.fraction});
  if (!drop_rng_.count(*id)) drop_rng_.emplace(*id, rng_.fork(1000 + static_cast<std::uint64_t>(*id)));
}

FrameFate FaultPlan::frame(int id, std::int64_t stamp_ns) {
  const auto it = cameras_.find(id);
  if (it == cameras_.end()) return FrameFate::Normal;
  bool blind = false;
  double keep = 1.0;
  for (const CameraSpell& s : it->second) {
    if (stamp_ns < s.from_ns || stamp_ns >= s.until_ns) continue;
    if (s.action == FaultAction::Blind) blind = true;
    if (s.action == FaultAction::Drop) keep *= 1.0 - s.fraction;
  }
  if (keep < 1.0 && drop_rng_.at(id).uniform() >= keep) return FrameFate::Drop;
  return blind ? FrameFate::Blind : FrameFate::Normal;
}

}  // namespace visform::world
