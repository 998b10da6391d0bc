#include "visform/formation/graph.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "visform/core/angles.hpp"
#include "visform/core/error.hpp"

namespace visform::formation {

namespace {
std::string edgeName(int leader, int follower) {
  return "edge " + std::to_string(leader) + " -> " + std::to_string(follower);
}
std::string fmt(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}
}  // namespace

void Graph::addRobot(int id) {
  if (!hasRobot(id)) robots_.push_back(id);
}

void Graph::setSpec(int follower, Spec spec) {
  for (auto& [id, s] : specs_) {
    if (id == follower) {
      s = std::move(spec);
      return;
    }
  }
  specs_.emplace_back(follower, std::move(spec));
}

bool Graph::hasRobot(int id) const {
  return std::find(robots_.begin(), robots_.end(), id) != robots_.end();
}

const Spec* Graph::spec(int follower) const {
  for (const auto& [id, s] : specs_)
    if (id == follower) return &s;
  return nullptr;
}

std::vector<int> Graph::leadersOf(int id) const {
  const Spec* s = spec(id);
  return s ? s->leaders : std::vector<int>{};
}

std::vector<int> Graph::followersOf(int id) const {
  std::vector<int> out;
  for (const auto& [f, s] : specs_)
    if (std::find(s.leaders.begin(), s.leaders.end(), id) != s.leaders.end()) out.push_back(f);
  return out;
}

std::vector<Issue> Graph::validate(const SpecBounds& b) const {
  std::vector<Issue> issues;
  if (robots_.empty()) issues.push_back({"formation", "has no robots"});
  for (const auto& [f, s] : specs_) {
    const std::string who = "robot " + std::to_string(f);
    if (!hasRobot(f)) issues.push_back({who, "has a spec but is not a robot of the scenario"});
    if (s.leaders.empty()) issues.push_back({who, "spec names no leader"});
    if (s.leaders.size() > 2)
      issues.push_back({who, "has " + std::to_string(s.leaders.size()) +
                                 " leaders; a follower takes 1 (leader-follower) or 2 "
                                 "(two-leader-follower)"});
    std::set<int> seen;
    for (int l : s.leaders) {
      const std::string e = edgeName(l, f);
      if (l == f) issues.push_back({e, "a robot cannot follow itself"});
      else if (!hasRobot(l)) issues.push_back({e, "leader " + std::to_string(l) + " is not a robot of the scenario"});
      if (!seen.insert(l).second) issues.push_back({e, "leader listed twice"});
    }
    const std::string e0 = s.leaders.empty() ? who : edgeName(s.leaders[0], f);
    if (!std::isfinite(s.ell) || s.ell < b.ell_min || s.ell > b.ell_max)
      issues.push_back({e0, "ell = " + fmt(s.ell) + " m is outside [" + fmt(b.ell_min) + ", " +
                                fmt(b.ell_max) + "]"});
    if (s.leaders.size() == 1) {
      if (!std::isfinite(s.second) || std::abs(s.second) > core::kPi)
        issues.push_back({e0, "alpha = " + fmt(s.second) + " rad is outside [-pi, pi]"});
    } else if (s.leaders.size() == 2) {
      const std::string e1 = edgeName(s.leaders[1], f);
      if (!std::isfinite(s.second) || s.second < b.ell_min || s.second > b.ell_max)
        issues.push_back({e1, "ell = " + fmt(s.second) + " m is outside [" + fmt(b.ell_min) +
                                  ", " + fmt(b.ell_max) + "]"});
      // When one leader follows the other with a known separation, the three
      // distances must form a proper triangle (sin delta_k != 0, eq 5.20).
      for (int a = 0; a < 2; ++a) {
        const Spec* ls = spec(s.leaders[1 - a]);
        if (ls && ls->leaders.size() == 1 && ls->leaders[0] == s.leaders[a]) {
          const double lij = ls->ell, lik = s.ell, ljk = s.second;
          if (lij >= lik + ljk || lik >= lij + ljk || ljk >= lij + lik)
            issues.push_back({who, "distances " + fmt(lik) + ", " + fmt(ljk) + " to leaders at " +
                                       fmt(lij) + " m apart form no triangle (sin delta = 0)"});
        }
      }
    }
    if (s.fallback && (!hasRobot(*s.fallback) || *s.fallback == f))
      issues.push_back({who, "fallback leader " + std::to_string(*s.fallback) + " is not another robot"});
  }
  // Cycles: depth-first search over leader edges.
  std::map<int, int> state;  // 0 new, 1 on stack, 2 done
  std::vector<int> stack;
  std::set<std::string> reported;
  auto dfs = [&](auto&& self, int v) -> void {
    state[v] = 1;
    stack.push_back(v);
    for (int l : leadersOf(v)) {
      if (!hasRobot(l)) continue;
      if (state[l] == 1) {
        auto it = std::find(stack.begin(), stack.end(), l);
        std::string cyc;
        for (auto p = it; p != stack.end(); ++p) cyc += std::to_string(*p) + " <- ";
        cyc += std::to_string(l);
        if (reported.insert(cyc).second)
          issues.push_back({edgeName(l, v), "closes a cycle (" + cyc + "); the graph must be acyclic"});
      } else if (state[l] == 0) {
        self(self, l);
      }
    }
    stack.pop_back();
    state[v] = 2;
  };
  for (int r : robots_)
    if (state[r] == 0) dfs(dfs, r);
  if (!robots_.empty() &&
      std::none_of(robots_.begin(), robots_.end(), [&](int r) { return isFormationLeader(r); }))
    issues.push_back({"formation", "has no leader (every robot follows another)"});
  return issues;
}

std::vector<int> Graph::topologicalOrder() const {
  std::vector<int> order;
  std::set<int> placed;
  while (order.size() < robots_.size()) {
    bool progress = false;
    for (int r : robots_) {
      if (placed.count(r)) continue;
      const auto ls = leadersOf(r);
      if (std::all_of(ls.begin(), ls.end(), [&](int l) { return placed.count(l) || !hasRobot(l); })) {
        order.push_back(r);
        placed.insert(r);
        progress = true;
      }
    }
    if (!progress) throw core::InputError("formation graph has a cycle; no topological order");
  }
  return order;
}

}  // namespace visform::formation
