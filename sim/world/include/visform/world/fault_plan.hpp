#pragma once
// The world's side of a fault campaign, without DDS or processes: which
// faults are due at a tick, what a camera fault does to a frame, and when a
// supervision policy starts an ended process again (all in sim time, so a
// lockstep run repeats them exactly). The world process asks the launcher to
// carry out the process actions (sim/world/app/fault_link.hpp).

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "visform/core/rng.hpp"
#include "visform/scenario/faults.hpp"

namespace visform::world {

enum class FrameFate { Normal, Blind, Drop };

class FaultPlan {
 public:
  // names: the scenario's fault targets (scenario::faultTargets).
  FaultPlan(const scenario::FaultSchedule& schedule, std::vector<std::string> names,
            const core::Rng& rng, std::int64_t dt_ns, std::int64_t end_ns);

  bool empty() const { return pending_.empty() && policies_.empty() && cameras_.empty(); }
  const std::vector<std::string>& names() const { return names_; }

  // The faults due at stamp_ns (at_ns <= stamp_ns), in order; each once.
  std::vector<scenario::Fault> takeDue(std::int64_t stamp_ns);
  // A fault from outside the schedule (the command line), due at once.
  void inject(scenario::Fault f);
  // A random campaign (swarm chaos): `entry` expanded from now_ns with a
  // generator of its own seed; processes it kills without a restart policy
  // get `policy`.
  int addCampaign(scenario::FaultEntry entry, std::uint64_t seed, std::int64_t now_ns,
                  const scenario::RestartPolicy& policy);

  // A process ended at now_ns (failure: SIGKILL, a crash, a non-zero exit).
  // Its restart policy may schedule a start: returned (and pending).
  std::optional<scenario::Fault> ended(const std::string& name, bool failure, std::int64_t now_ns);

  // A camera fault began (Blind or Drop on robot<k>/camera).
  void beginCamera(const scenario::Fault& f);
  // What happens to robot `id`'s frame stamped stamp_ns.
  FrameFate frame(int id, std::int64_t stamp_ns);

 private:
  struct CameraSpell {
    scenario::FaultAction action;
    std::int64_t from_ns, until_ns;
    double fraction;
  };
  const scenario::RestartPolicy* policyFor(const std::string& name) const;

  std::vector<std::string> names_;
  core::Rng rng_;
  std::int64_t dt_ns_, end_ns_;
  std::vector<scenario::Fault> pending_;  // in time order
  std::vector<scenario::RestartPolicy> policies_;
  std::vector<scenario::RestartPolicy> campaign_policies_;  // after the scenario's
  std::map<std::string, int> restarts_;                     // by process
  std::map<int, std::vector<CameraSpell>> cameras_;
  std::map<int, core::Rng> drop_rng_;
};

// robot<k>/... -> k, or nullopt.
std::optional<int> robotOf(const std::string& target);

}  // namespace visform::world
