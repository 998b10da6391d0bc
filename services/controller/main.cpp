// visform-controller --robot K <scenario.yaml>
//
// Robot K's controller (docs/architecture.md §1): its own odometry and vision observations
// in, its cmd_vel out, one per world control tick. A formation leader runs its
// reference trajectory; a follower its law (PSFB / RSFB / OFB) from the scenario.

#include <optional>

#include "controller_app.hpp"
#include "visform/cli/program.hpp"
#include "visform/cli/robot_service.hpp"

int main(int argc, char** argv) {
  namespace cli = visform::cli;
  namespace dds = visform::dds;
  namespace scenario = visform::scenario;
  cli::Program program("visform-controller",
                       "visform-controller: one robot's formation controller");
  CLI::App& app = program.app();
  cli::RobotServiceArgs args;
  cli::addRobotServiceOptions(app, args);
  std::optional<double> obs_timeout;
  bool verbose = false;
  app.add_option("--observation-timeout", obs_timeout,
                 "lockstep: wall seconds a tick waits for its frame's observations (default: "
                 "the scenario's world.command_timeout + 11, longer than the world waits)")
      ->check(cli::positive());
  app.add_flag("-v,--verbose", verbose, "print every change of the law's status");
  bool delayed = false;
  app.add_flag("--delayed-actuation", delayed,
               "realtime: the law integrates on the last command sent, not on odometry's velocity "
               "(links that delay commands; deploy/swarm up --delay sets it)");
  std::string trace_path;
  app.add_option("--trace", trace_path,
                 "write a CSV of each command's stamp and the frame it used (latency)");
  std::string safety_log;
  app.add_option("--safety-log", safety_log,
                 "write a CSV of the safety filter's interventions (start and end, sim time)");
  return program.run(argc, argv, [&] {
    dds::ShutdownSignal shutdown;
    const scenario::Scenario sc = scenario::loadScenario(args.scenario_path);
    sc.robot(args.robot);  // unknown id: InputError naming it
    visform::controller_service::ControllerOptions opt;
    opt.robot = args.robot;
    opt.lockstep = args.lockstep(sc.world.mode);
    program.schedule(opt.lockstep);
    opt.observation_timeout = obs_timeout;
    opt.verbose = verbose;
    opt.delayed_actuation = delayed && !opt.lockstep;
    opt.trace_path = trace_path;
    opt.safety_log_path = safety_log;
    visform::controller_service::ControllerApp service(sc, opt, shutdown);
    return service.run();
  });
}
