// visform-sim: the ideal-sensing formation simulator (docs/tools.md, "visform-sim").

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

#include "ideal_sim.hpp"
#include "visform/cli/program.hpp"
#include "visform/metrics/run_files.hpp"
#include "visform/metrics/string_report.hpp"
#include "visform/metrics/summary.hpp"

using namespace visform;

int main(int argc, char** argv) {
  cli::Program program(
      "visform-sim",
      "visform-sim: simulate a formation with ideal (exact or noisy) relative sensing.\n"
      "Writes trajectory.csv, errors.csv, run.json, status.json, events.json, summary.json\n"
      "and PNG plots to a run folder (docs/run-folder.md).");
  CLI::App& app = program.app();
  std::string scenario_path, out;
  bool no_plots = false, quiet = false, string = false;
  double string_from = 0.0;
  app.add_option("scenario", scenario_path, "scenario YAML file")->required();
  app.add_option("--out", out, "run folder (default: runs/<scenario>-<UTC time>)");
  app.add_flag("--no-plots", no_plots, "skip the PNG plots");
  app.add_flag("-q,--quiet", quiet, "print only the run folder");
  app.add_flag("--string", string,
               "also report string stability: each link's peak and RMS error over its leader's "
               "(string.json, string.png)");
  app.add_option("--string-from", string_from, "start of the string report's window [s] (default 0)")
      ->check(CLI::NonNegativeNumber);
  double drive_gain = 0.0;
  app.add_option("--drive-gain", drive_gain,
                 "drives track the commanded velocities with this gain [1/s] (the world's: 100) instead of "
                 "applying the laws' force and torque")
      ->check(CLI::NonNegativeNumber);
  return program.run(argc, argv, [&] {
    const auto sc = scenario::loadScenario(scenario_path);
    metrics::RunInfo info;
    info.tool = "visform-sim";
    info.scenario = sc.name;
    info.scenario_file = sc.path;
    info.seed = sc.seed;
    info.mode = "ideal";
    info.measure = sc.measurement.noise ? "ideal+noise" : "ideal";
    info.dt = sc.time.dt;
    info.duration = sc.time.duration;
    const metrics::RunFolder folder(out, info);
    const std::string& dir = folder.dir();
    std::filesystem::copy_file(scenario_path, dir + "/scenario.yaml",
                               std::filesystem::copy_options::overwrite_existing);

    const auto wall0 = std::chrono::steady_clock::now();
    auto elapsed = [&] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    };
    auto progress = [&](double t) {
      // Only runs long enough for a person to wonder get progress lines.
      if (!quiet && elapsed() > 2.0)
        std::fprintf(stderr, "\r  t = %6.1f / %.1f s  (x%.1f real time)", t, sc.time.duration,
                     t / elapsed());
    };
    sim::IdealOptions options;
    options.progress = progress;
    options.drive_gain = drive_gain;
    const auto run = sim::runIdeal(sc, options);
    const double wall = elapsed();
    if (!quiet && wall > 2.0) std::fprintf(stderr, "\n");

    metrics::writeTrajectoryCsv(dir + "/trajectory.csv", run.trajectory);
    metrics::writeErrorsCsv(dir + "/errors.csv", run.trajectory, run.errors);
    folder.writeEvents(run.events);
    const auto summary = metrics::summarize(sc, run.trajectory, run.errors);
    metrics::RunOutcome outcome;
    outcome.events = run.events.size();
    outcome.wall_time_s = wall;
    outcome.safety = metrics::safetySummary(sc, run.events, summary.duration_s);
    folder.writeSummary(summary, outcome);
    metrics::RunStatus status;
    status.state = metrics::RunState::Done;
    status.t = summary.duration_s;
    status.duration = sc.time.duration;
    status.tick = static_cast<std::int64_t>(run.trajectory.t.size()) - 1;
    status.rtf = wall > 0 ? summary.duration_s / wall : 0.0;
    status.alive = run.trajectory.ids;
    status.events = run.events.size();
    folder.writeStatus(status);
    if (!no_plots) metrics::plotRunFolder(dir);
    std::optional<metrics::StringReport> report;
    if (string) {
      report = metrics::stringReport(sc, run.trajectory, run.errors, string_from);
      std::ofstream(dir + "/string.json") << metrics::toJson(*report).dump(2) << '\n';
      if (!no_plots) metrics::plotStringReport(dir + "/string.json", dir + "/string.png");
    }

    if (!quiet) {
      std::printf("scenario %s: %.1f s simulated in %.3f s wall (x%.0f real time)\n", sc.name.c_str(),
                  sc.time.duration, wall, wall > 0 ? sc.time.duration / wall : 0.0);
      std::printf("%s", metrics::formatTable(summary).c_str());
      std::printf("%s", metrics::formatSafety(*outcome.safety).c_str());
      if (report) std::printf("%s", metrics::formatTable(*report).c_str());
    }
    std::printf("run folder: %s\n", dir.c_str());
    return cli::kExitOk;
  });
}
