// visform-world <scenario.yaml> [--out DIR] [--mode lockstep|realtime] [--measure vision|oracle]
//
// The world of one experiment (docs/architecture.md §1, §3): Bullet physics at 1 kHz, every
// robot's camera, the sim clock, ground truth. Reads each robot's cmd_vel,
// writes its frames (or, with --measure oracle, exact observations), odometry
// and pan state, and a run folder (docs/run-folder.md): ground_truth.csv,
// events.json, world.log, errors.csv, summary.json, run.json, status.json.
// Exit codes: 0 the run ended (or was stopped), 1 some robot's services never
// came up (or another error), 2 bad command line or scenario.

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "visform/core/error.hpp"
#include "visform/core/scheduling.hpp"
#include "visform/dds/dds.hpp"
#include "visform/scenario/scenario.hpp"
#include "world_app.hpp"

int main(int argc, char** argv) {
  namespace core = visform::core;
  namespace dds = visform::dds;
  namespace scenario = visform::scenario;
  CLI::App cli{"visform-world: physics, cameras, clock and ground truth of one experiment"};
  std::string scenario_path, out_dir, mode, measure = "vision";
  double timeout = 0.0, startup = 30.0;
  cli.add_option("scenario", scenario_path, "scenario YAML file")->required();
  cli.add_option("--out", out_dir,
                 "run folder (default runs/<scenario>-<UTC yyyymmddThhmmssZ>, docs/run-folder.md)");
  cli.add_option("--mode", mode, "lockstep (default: the scenario's world.mode) or realtime")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  cli.add_option("--measure", measure,
                 "vision (render frames for the vision services) or oracle (exact observations)")
      ->check(CLI::IsMember({"vision", "oracle"}));
  CLI::Option* timeout_opt = cli.add_option(
      "--command-timeout", timeout,
      "wall seconds before a silent robot is declared dead, 0 < S <= 86400 (default: the "
      "scenario's world.command_timeout)");
  cli.add_option("--startup-timeout", startup,
                 "wall seconds to wait for every robot's services, together, 0 < S <= 86400 "
                 "(default 30)");
  try {
    cli.parse(argc, argv);
    const auto seconds = [](const char* flag, double s) {
      if (std::isfinite(s) && s > 0 && s <= 86400) return;
      std::ostringstream got;
      got << s;
      throw CLI::ValidationError(flag, "must be a number of seconds in (0, 86400], not " + got.str());
    };
    if (timeout_opt->count() > 0) seconds("--command-timeout", timeout);
    seconds("--startup-timeout", startup);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return cli.exit(e);
    std::cerr << "visform-world: " << e.what() << '\n';
    return 2;
  }

  // llvmpipe rasterizes on the thread that draws: the world draws on threads
  // of its own (FramePipeline, one per core), and handing each frame's tiles
  // to llvmpipe's own rasterizer threads cost more in wake-ups than it
  // parallelised (15-robot bench, 4 interleaved rounds: RTF +8 %, CPU per
  // simulated s -10 %, context switches -13 %). Set before any thread starts
  // (setenv is not thread-safe) and before EGL opens its display; a value
  // the user set wins.
  setenv("LP_NUM_THREADS", "0", 0);
  try {
    dds::ShutdownSignal shutdown;
    const scenario::Scenario sc = scenario::loadScenario(scenario_path);
    visform::world::WorldOptions opt;
    opt.out_dir = out_dir;  // empty: the default, time-stamped run folder
    opt.lockstep = (mode.empty() ? sc.world.mode : mode) == "lockstep";
    // Lockstep is a throughput job: SCHED_BATCH or SCHED_FIFO (core/scheduling.hpp).
    if (opt.lockstep) {
      opt.scheduling = core::useLockstepScheduling();
      if (opt.scheduling != "batch")
        std::cerr << "visform-world: lockstep scheduling " << opt.scheduling << '\n';
    }
    opt.oracle = measure == "oracle";
    opt.command_timeout = timeout_opt->count() > 0 ? timeout : sc.world.command_timeout;
    opt.startup_timeout = startup;
    visform::world::WorldApp app(sc, opt, shutdown);
    const int rc = app.run();
    if (const std::string note = core::realtimeDemotionNote(); !note.empty())
      std::cerr << "visform-world: " << note << '\n';
    return rc;
  } catch (const core::InputError& e) {
    std::cerr << "visform-world: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "visform-world: error: " << e.what() << '\n';
    return 1;
  }
}
