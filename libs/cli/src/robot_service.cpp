#include "visform/cli/robot_service.hpp"

#include "visform/cli/program.hpp"

namespace visform::cli {

void addRobotServiceOptions(CLI::App& app, RobotServiceArgs& args) {
  app.add_option("--robot", args.robot, "robot id K")->required()->check(nonNegative());
  app.add_option("scenario", args.scenario_path, "scenario YAML file")->required();
  app.add_option("--mode", args.mode, "lockstep or realtime (default: the scenario's world.mode)")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
}

}  // namespace visform::cli
