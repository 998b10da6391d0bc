// visform-controller --robot K <scenario.yaml>
//
// Robot K's controller (docs/architecture.md §1): its own odometry and vision observations
// in, its cmd_vel out, one per world control tick. A formation leader runs its
// reference trajectory; a follower its law (PSFB / RSFB / OFB) from the scenario.

#include <CLI/CLI.hpp>
#include <iostream>

#include "controller_app.hpp"
#include "visform/core/error.hpp"
#include "visform/core/scheduling.hpp"

int main(int argc, char** argv) {
  namespace core = visform::core;
  namespace dds = visform::dds;
  namespace scenario = visform::scenario;
  CLI::App cli{"visform-controller: one robot's formation controller"};
  int robot = -1;
  std::string scenario_path, mode;
  double obs_timeout = 1.0;
  bool verbose = false;
  cli.add_option("--robot", robot, "robot id K")->required();
  cli.add_option("scenario", scenario_path, "scenario YAML file")->required();
  cli.add_option("--mode", mode, "lockstep or realtime (default: the scenario's world.mode)")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  cli.add_option("--observation-timeout", obs_timeout,
                 "lockstep: wall seconds to wait for a frame's observations")
      ->check(CLI::PositiveNumber);
  cli.add_flag("-v,--verbose", verbose, "print every change of the law's status");
  std::string trace_path;
  cli.add_option("--trace", trace_path,
                 "write a CSV of each command's stamp and the frame it used (latency)");
  CLI11_PARSE(cli, argc, argv);
  try {
    dds::ShutdownSignal shutdown;
    const scenario::Scenario sc = scenario::loadScenario(scenario_path);
    sc.robot(robot);  // unknown id: InputError naming it
    visform::controller::ControllerOptions opt;
    opt.robot = robot;
    opt.lockstep = (mode.empty() ? sc.world.mode : mode) == "lockstep";
    // Lockstep is a throughput job: SCHED_BATCH or SCHED_FIFO (core/scheduling.hpp).
    if (opt.lockstep)
      if (const std::string policy = core::useLockstepScheduling(); policy != "batch")
        std::cerr << "visform-controller: lockstep scheduling " << policy << '\n';
    opt.observation_timeout = obs_timeout;
    opt.verbose = verbose;
    opt.trace_path = trace_path;
    visform::controller::ControllerApp app(sc, opt, shutdown);
    const int rc = app.run();
    if (const std::string note = core::realtimeDemotionNote(); !note.empty())
      std::cerr << "visform-controller: " << note << '\n';
    return rc;
  } catch (const core::InputError& e) {
    std::cerr << "visform-controller: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "visform-controller: error: " << e.what() << '\n';
    return 1;
  }
}
