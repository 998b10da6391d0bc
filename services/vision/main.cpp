// visform-vision --robot K <scenario.yaml>
//
// Robot K's vision (docs/architecture.md §1): its own camera frames in, one Observations
// per frame out (every robot it sees: ell, alpha, theta of eq 4.1–4.4, named
// by marker ID; empty when nothing is seen), and its camera's pan command.

#include <CLI/CLI.hpp>
#include <iostream>
#include <opencv2/core/utility.hpp>

#include "visform/core/error.hpp"
#include "visform/core/scheduling.hpp"
#include "vision_app.hpp"

int main(int argc, char** argv) {
  namespace core = visform::core;
  namespace dds = visform::dds;
  namespace scenario = visform::scenario;
  CLI::App cli{"visform-vision: one robot's marker detection and relative pose"};
  int robot = -1;
  std::string scenario_path, mode;
  cli.add_option("--robot", robot, "robot id K")->required();
  cli.add_option("scenario", scenario_path, "scenario YAML file")->required();
  cli.add_option("--mode", mode, "lockstep or realtime (default: the scenario's world.mode)")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  std::string log_path;
  cli.add_option("--log", log_path,
                 "write every observation (and frames with none) to this CSV file");
  bool whole = false;
  cli.add_flag("--whole-frames", whole,
               "ask for and search every frame whole (default: ask the camera for a readout "
               "window around the last frame's leaders, search whole frames around them; the "
               "whole frame every 8th frame and after a leader went missing)");
  CLI11_PARSE(cli, argc, argv);
  // One thread: a swarm runs a vision process per robot on few cores, and
  // OpenCV's worker pools would only hand frames between threads.
  cv::setNumThreads(1);
  try {
    dds::ShutdownSignal shutdown;
    const scenario::Scenario sc = scenario::loadScenario(scenario_path);
    sc.robot(robot);
    visform::vision_service::VisionOptions opt;
    opt.robot = robot;
    opt.lockstep = (mode.empty() ? sc.world.mode : mode) == "lockstep";
    // Lockstep is a throughput job: SCHED_BATCH or SCHED_FIFO (core/scheduling.hpp).
    if (opt.lockstep)
      if (const std::string policy = core::useLockstepScheduling(); policy != "batch")
        std::cerr << "visform-vision: lockstep scheduling " << policy << '\n';
    opt.log_path = log_path;
    opt.roi = !whole;
    visform::vision_service::VisionApp app(sc, opt, shutdown);
    const int rc = app.run();
    if (const std::string note = core::realtimeDemotionNote(); !note.empty())
      std::cerr << "visform-vision: " << note << '\n';
    return rc;
  } catch (const core::InputError& e) {
    std::cerr << "visform-vision: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "visform-vision: error: " << e.what() << '\n';
    return 1;
  }
}
