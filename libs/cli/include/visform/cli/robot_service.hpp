#pragma once
// The command line a robot's own service (visform-controller, visform-vision)
// starts with: which robot, which scenario, and how it is clocked.
//
//   cli::RobotServiceArgs args;
//   cli::addRobotServiceOptions(program.app(), args);
//   ... sc = scenario::loadScenario(args.scenario_path);
//   program.schedule(args.lockstep(sc.world.mode));

#include <CLI/CLI.hpp>
#include <string>

namespace visform::cli {

struct RobotServiceArgs {
  int robot = 0;              // --robot K, required
  std::string scenario_path;  // <scenario.yaml>, required
  std::string mode;           // --mode lockstep|realtime; empty: the scenario's world.mode

  // Lockstep or not: --mode if given, else the scenario's world.mode.
  bool lockstep(const std::string& scenario_mode) const {
    return (mode.empty() ? scenario_mode : mode) == "lockstep";
  }
};

// Adds --robot, <scenario> and --mode to `app`, parsed into `args`.
void addRobotServiceOptions(CLI::App& app, RobotServiceArgs& args);

}  // namespace visform::cli
