// visform-scenario-info: validates a scenario and prints what launchers and
// scripts need from it as JSON (robots, roles, leaders, time, world), so that
// they never parse YAML themselves.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "visform/core/error.hpp"
#include "visform/scenario/markers.hpp"
#include "visform/scenario/scenario.hpp"

using namespace visform;

int main(int argc, char** argv) {
  CLI::App app{"visform-scenario-info: check a scenario and print its robots and settings as JSON"};
  std::string path;
  app.add_option("scenario", path, "scenario YAML file")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    const auto sc = scenario::loadScenario(path);
    scenario::checkMarkerIds(sc);  // the world draws, and the vision reads, these faces
    nlohmann::json j;
    j["name"] = sc.name;
    j["seed"] = sc.seed;
    j["dt"] = sc.time.dt;
    j["duration"] = sc.time.duration;
    j["camera_period"] = sc.camera.period;
    j["world_mode"] = sc.world.mode;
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
    return 0;
  } catch (const core::InputError& e) {
    std::fprintf(stderr, "visform-scenario-info: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "visform-scenario-info: error: %s\n", e.what());
    return 1;
  }
}
