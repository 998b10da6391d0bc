// visform-world <scenario.yaml> [--out DIR] [--mode lockstep|realtime] [--measure vision|oracle]
//
// The world of one experiment (docs/architecture.md §1, §3): Bullet physics at 1 kHz, every
// robot's camera, the sim clock, ground truth. Reads each robot's cmd_vel,
// writes its frames (or, with --measure oracle, exact observations), odometry
// and pan state, and a run folder (docs/run-folder.md): ground_truth.csv,
// events.json, world.log, errors.csv, summary.json, run.json, status.json.
// Exit codes: 0 the run ended (or was stopped), 1 some robot's services never
// came up (or another error), 2 bad command line or scenario.

#include <cstdio>
#include <cstdlib>
#include <optional>

#include "visform/cli/program.hpp"
#include "visform/core/error.hpp"
#include "visform/dds/dds.hpp"
#include "visform/scenario/scenario.hpp"
#include "world_app.hpp"

int main(int argc, char** argv) {
  namespace cli = visform::cli;
  namespace dds = visform::dds;
  namespace scenario = visform::scenario;
  cli::Program program("visform-world",
                       "visform-world: physics, cameras, clock and ground truth of one experiment");
  CLI::App& app = program.app();
  std::string scenario_path, out_dir, mode, measure = "vision";
  std::optional<double> timeout;
  double startup = 30.0;
  double delay_ms = 0.0, jitter_ms = 0.0;
  app.add_option("scenario", scenario_path, "scenario YAML file")->required();
  app.add_option("--out", out_dir,
                 "run folder (default runs/<scenario>-<UTC yyyymmddThhmmssZ>, docs/run-folder.md)");
  app.add_option("--mode", mode, "lockstep (default: the scenario's world.mode) or realtime")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--measure", measure,
                 "vision (render frames for the vision services) or oracle (exact observations)")
      ->check(CLI::IsMember({"vision", "oracle"}));
  // Seconds: more than a day is a typo, not a timeout.
  app.add_option("--command-timeout", timeout,
                 "wall seconds before a silent robot is declared dead (default: the scenario's "
                 "world.command_timeout)")
      ->check(cli::positive())
      ->check(cli::inRange(0, 86400));
  std::string fault_fds;
  app.add_option("--fault-fds", fault_fds,
                 "R,W: the launcher's fault pipes (deploy/swarm up passes them; docs/architecture.md §3)");
  app.add_option("--startup-timeout", startup,
                 "wall seconds to wait for every robot's services, together")
      ->check(cli::positive())
      ->check(cli::inRange(0, 86400));
  double stall = 0.0;
  app.add_option("--startup-stall", stall,
                 "with --fault-fds: services still unmatched after this many wall seconds without "
                 "start-up progress are started again by the launcher, at most 3 times each, and the wait "
                 "lasts at least twice this after the last progress (deploy/swarm up --secure sets it; "
                 "default 0: never)")
      ->check(CLI::Range(0.0, 86400.0));

  app.add_option("--command-delay", delay_ms,
                 "realtime: apply every robot's commands this many ms after they arrive (a link delay "
                 "for hosts without netem; default 0)")
      ->check(CLI::Range(0.0, 10000.0));
  app.add_option("--command-jitter", jitter_ms,
                 "realtime: std dev of a seeded normal jitter on --command-delay, ms (default 0)")
      ->check(CLI::Range(0.0, 10000.0));

  // llvmpipe rasterizes on the thread that draws: the world draws on threads
  // of its own (FramePipeline, one per core), and handing each frame's tiles
  // to llvmpipe's own rasterizer threads costs more in wake-ups than it
  // parallelises. Set before any thread starts
  // (setenv is not thread-safe) and before EGL opens its display; a value
  // the user set wins.
  setenv("LP_NUM_THREADS", "0", 0);
  return program.run(argc, argv, [&] {
    dds::ShutdownSignal shutdown;
    const scenario::Scenario sc = scenario::loadScenario(scenario_path);
    visform::world::WorldOptions opt;
    opt.out_dir = out_dir;  // empty: the default, time-stamped run folder
    opt.lockstep = (mode.empty() ? sc.world.mode : mode) == "lockstep";
    opt.scheduling = program.schedule(opt.lockstep);
    opt.oracle = measure == "oracle";
    opt.command_timeout = timeout.value_or(sc.world.command_timeout);
    opt.startup_timeout = startup;
    opt.startup_stall = stall;
    opt.command_delay = delay_ms * 1e-3;
    opt.command_jitter = jitter_ms * 1e-3;
    if (!fault_fds.empty()) {
      int r = -1, w = -1;
      char tail = 0;
      if (std::sscanf(fault_fds.c_str(), "%d,%d%c", &r, &w, &tail) != 2 || r < 0 || w < 0)
        throw visform::core::InputError("--fault-fds '" + fault_fds + "': want R,W (two file descriptors)");
      opt.fault_fds = std::make_pair(r, w);
    }
    visform::world::WorldApp world(sc, opt, shutdown);
    return world.run();
  });
}
