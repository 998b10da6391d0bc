#pragma once
// The formation control graph of §2.3: robots are vertices, each directed edge
// leader → follower carries the follower's specification. In-degree 0 is a
// formation leader (reference trajectory), 1 a separation–bearing follower
// (s = (ell, alpha)), 2 a separation–separation follower (s = (ell_ik, ell_jk)).

#include <optional>
#include <string>
#include <vector>

namespace visform::formation {

struct Spec {
  std::vector<int> leaders;  // 1 (lf) or 2 (2lf) robot ids, in order i, j
  double ell = 0.0;          // lf: desired ell_ik [m]; 2lf: desired ell_ik
  double second = 0.0;       // lf: desired alpha_ik [rad] (eq 5.2); 2lf: desired ell_jk [m]
  std::optional<int> fallback;  // leader to follow (lf) if a 2lf leader is lost (Remark 5.1.5)
};

struct SpecBounds {
  double ell_min = 0.3;  // below this robots collide [m]
  double ell_max = 20.0;
};

// One problem found by validate(): names the edge (or robot) and the reason.
struct Issue {
  std::string where;   // e.g. "edge 1 -> 3" or "robot 4"
  std::string reason;
  std::string str() const { return where + ": " + reason; }
};

class Graph {
 public:
  void addRobot(int id);
  // Declares robot `follower`'s spec; edges leader → follower are implied.
  void setSpec(int follower, Spec spec);

  const std::vector<int>& robots() const { return robots_; }
  bool hasRobot(int id) const;
  const Spec* spec(int follower) const;  // nullptr for a formation leader
  std::vector<int> leadersOf(int id) const;
  std::vector<int> followersOf(int id) const;
  int inDegree(int id) const { return static_cast<int>(leadersOf(id).size()); }
  bool isFormationLeader(int id) const { return inDegree(id) == 0; }

  // Every problem, in a stable order; empty when the graph is a valid formation.
  std::vector<Issue> validate(const SpecBounds& bounds = {}) const;
  // Leaders before followers. Requires an acyclic graph (throws core::InputError otherwise).
  std::vector<int> topologicalOrder() const;

 private:
  std::vector<int> robots_;
  std::vector<std::pair<int, Spec>> specs_;
};

}  // namespace visform::formation
