// visform-scenario-info: validates a scenario and prints what launchers and
// scripts need from it as JSON (robots, roles, leaders, time, world), so that
// they never parse YAML themselves. --check: whether every follower's spec is
// feasible along its leader's trajectory (scenario/feasibility.hpp).

#include <cstdio>
#include <nlohmann/json.hpp>

#include "visform/cli/program.hpp"
#include "visform/scenario/feasibility.hpp"
#include "visform/scenario/markers.hpp"
#include "visform/scenario/scenario.hpp"

using namespace visform;

int main(int argc, char** argv) {
  cli::Program program(
      "visform-scenario-info",
      "visform-scenario-info: check a scenario and print its robots and settings as JSON");
  std::string path;
  bool check = false;
  CLI::App& app = program.app();
  app.add_option("scenario", path, "scenario YAML file")->required();
  app.add_flag("--check", check,
               "instead: the speed and turn rate each follower's spec demands along its leader's "
               "trajectory; one line per follower beyond vmax or its turn bound, exit code 3 then");
  return program.run(argc, argv, [&] {
    const auto sc = scenario::loadScenario(path);
    scenario::checkMarkerIds(sc);  // the world draws, and the vision reads, these faces
    if (check) {
      const auto f = scenario::checkFeasibility(sc);
      for (const auto& v : f.violations) std::printf("%s\n", scenario::message(v).c_str());
      double worst_v = -1.0, worst_w = -1.0;
      int rv = 0, rw = 0;
      for (const auto& d : f.robots) {
        if (!sc.robot(d.robot).follow) continue;  // a formation leader drives its own trajectory
        if (d.max_v / d.vmax > worst_v) worst_v = d.max_v / d.vmax, rv = d.robot;
        if (d.max_w / d.wbound > worst_w) worst_w = d.max_w / d.wbound, rw = d.robot;
      }
      std::printf("%s: %s; most demanded: robot %d at %.0f%% of vmax, robot %d at %.0f%% of its turn bound\n",
                  path.c_str(), f.ok() ? "every spec is feasible" : "INFEASIBLE", rv, 100.0 * worst_v, rw,
                  100.0 * worst_w);
      return f.ok() ? 0 : 3;
    }
    nlohmann::json j;
    j["name"] = sc.name;
    j["seed"] = sc.seed;
    j["dt"] = sc.time.dt;
    j["duration"] = sc.time.duration;
    j["camera_period"] = sc.camera.period;
    j["world_mode"] = sc.world.mode;
    j["safety"] = {{"enabled", sc.safety.enabled},
                   {"distance", sc.safety.distance},
                   {"gamma", sc.safety.gamma},
                   {"memory", sc.safety.memory},
                   {"leaders", sc.safety.leaders}};
    j["order"] = sc.graph.topologicalOrder();
    j["robots"] = nlohmann::json::array();
    for (const auto& r : sc.robots) {
      nlohmann::json o;
      o["id"] = r.id;
      o["name"] = r.name();
      o["role"] = r.isLeader() ? "leader" : "follower";
      o["leaders"] = r.follow ? r.follow->leaders : std::vector<int>{};
      o["d"] = r.limits.d;  // camera offset ahead of the axle [m]
      if (r.follow) {
        o["spec"] = {{"ell", r.follow->ell}, {"second", r.follow->second}};
        if (r.follow->fallback) o["spec"]["fallback"] = *r.follow->fallback;
      }
      j["robots"].push_back(o);
    }
    std::printf("%s\n", j.dump().c_str());
    return cli::kExitOk;
  });
}
