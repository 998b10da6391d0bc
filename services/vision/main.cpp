// visform-vision --robot K <scenario.yaml>
//
// Robot K's vision (docs/architecture.md §1): its own camera frames in, one Observations
// per frame out (every robot it sees: ell, alpha, theta of eq 4.1–4.4, named
// by marker ID; empty when nothing is seen), and its camera's pan command.

#include <opencv2/core/utility.hpp>

#include "visform/cli/program.hpp"
#include "visform/cli/robot_service.hpp"
#include "vision_app.hpp"

int main(int argc, char** argv) {
  namespace cli = visform::cli;
  namespace dds = visform::dds;
  namespace scenario = visform::scenario;
  cli::Program program("visform-vision",
                       "visform-vision: one robot's marker detection and relative pose");
  CLI::App& app = program.app();
  cli::RobotServiceArgs args;
  cli::addRobotServiceOptions(app, args);
  std::string log_path;
  app.add_option("--log", log_path,
                 "write every observation (and frames with none) to this CSV file");
  bool whole = false;
  app.add_flag("--whole-frames", whole,
               "ask for and search every frame whole (default: ask the camera for a readout "
               "window around the last frame's leaders, search whole frames around them; the "
               "whole frame every 8th frame and after a leader went missing)");
  return program.run(argc, argv, [&] {
    // One thread: a swarm runs a vision process per robot on few cores, and
    // OpenCV's worker pools would only hand frames between threads.
    cv::setNumThreads(1);
    dds::ShutdownSignal shutdown;
    const scenario::Scenario sc = scenario::loadScenario(args.scenario_path);
    sc.robot(args.robot);  // unknown id: InputError naming it
    visform::vision_service::VisionOptions opt;
    opt.robot = args.robot;
    opt.lockstep = args.lockstep(sc.world.mode);
    program.schedule(opt.lockstep);
    opt.log_path = log_path;
    opt.roi = !whole;
    visform::vision_service::VisionApp service(sc, opt, shutdown);
    return service.run();
  });
}
