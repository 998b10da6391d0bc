// visform-sim: the ideal-sensing formation simulator (README, "visform-sim").

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>

#include "ideal_sim.hpp"
#include "visform/core/error.hpp"
#include "visform/metrics/run_folder.hpp"
#include "visform/metrics/summary.hpp"

using namespace visform;

int main(int argc, char** argv) {
  CLI::App app{"visform-sim: simulate a formation with ideal (exact or noisy) relative sensing.\n"
               "Writes trajectory.csv, errors.csv, summary.json and PNG plots to a run folder."};
  std::string scenario_path, out;
  bool no_plots = false, quiet = false;
  app.add_option("scenario", scenario_path, "scenario YAML file")->required();
  app.add_option("--out", out, "run folder (default: runs/<scenario>-<UTC time>)");
  app.add_flag("--no-plots", no_plots, "skip the PNG plots");
  app.add_flag("-q,--quiet", quiet, "print only the run folder");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  try {
    const auto sc = scenario::loadScenario(scenario_path);
    const std::string dir = metrics::makeRunFolder(out, sc.name);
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
    const auto run = sim::runIdeal(sc, options);
    const double wall = elapsed();
    if (!quiet && wall > 2.0) std::fprintf(stderr, "\n");

    metrics::writeTrajectoryCsv(dir + "/trajectory.csv", run.trajectory);
    metrics::writeErrorsCsv(dir + "/errors.csv", run.trajectory, run.errors);
    {
      std::ofstream ev(dir + "/events.log");
      for (const auto& e : run.events) ev << e << '\n';
    }
    const auto summary = metrics::summarize(sc, run.trajectory, run.errors);
    auto j = metrics::toJson(summary);
    j["measurement"] = sc.measurement.noise ? "ideal+noise" : "ideal";
    j["wall_time_s"] = wall;
    j["real_time_factor"] = wall > 0 ? nlohmann::json(sc.time.duration / wall) : nlohmann::json(nullptr);
    std::ofstream(dir + "/summary.json") << j.dump(2) << '\n';
    if (!no_plots) metrics::plotRunFolder(dir);

    if (!quiet) {
      std::printf("scenario %s: %.1f s simulated in %.3f s wall (x%.0f real time)\n", sc.name.c_str(),
                  sc.time.duration, wall, wall > 0 ? sc.time.duration / wall : 0.0);
      std::printf("%s", metrics::formatTable(summary).c_str());
    }
    std::printf("run folder: %s\n", dir.c_str());
    return 0;
  } catch (const core::InputError& e) {
    std::fprintf(stderr, "visform-sim: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "visform-sim: error: %s\n", e.what());
    return 1;
  }
}
