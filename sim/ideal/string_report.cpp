// visform-string-report: the string-stability report (metrics/string_report.hpp)
// of finished runs, from their run folders: scenario.yaml and the ground truth
// (trajectory.csv of visform-sim, ground_truth.csv of a swarm). For vision
// runs, which visform-sim --string cannot make; several folders give one plot.

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <CLI/CLI.hpp>

#include "visform/core/error.hpp"
#include "visform/metrics/run_log.hpp"
#include "visform/metrics/string_report.hpp"

using namespace visform;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
  CLI::App app{"visform-string-report: each link's peak and RMS error over its leader's, from run folders.\n"
               "Writes <run>/string.json; --plot draws every run's error against chain depth."};
  std::vector<std::string> runs;
  double from = 0.0;
  std::string plot;
  app.add_option("runs", runs, "run folders")->required()->check(CLI::ExistingDirectory);
  app.add_option("--from", from, "start of the window [s] (default 0)")->check(CLI::NonNegativeNumber);
  app.add_option("--plot", plot, "PNG of error against chain depth for all the runs");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    std::vector<std::string> jsons;
    for (const auto& dir : runs) {
      const auto sc = scenario::loadScenario((fs::path(dir) / "scenario.yaml").string());
      fs::path truth = fs::path(dir) / "trajectory.csv";
      if (!fs::exists(truth)) truth = fs::path(dir) / "ground_truth.csv";
      if (!fs::exists(truth))
        throw core::InputError(dir + ": no trajectory.csv or ground_truth.csv (is it a run folder?)");
      const auto log = metrics::readTrajectoryCsv(truth.string());
      const auto report = metrics::stringReport(sc, log, metrics::computeErrors(sc, log), from);
      const std::string out = (fs::path(dir) / "string.json").string();
      std::ofstream(out) << metrics::toJson(report).dump(2) << '\n';
      std::printf("%s%s: %s\n", metrics::formatTable(report).c_str(), dir.c_str(), out.c_str());
      jsons.push_back(out);
    }
    if (!plot.empty()) {
      // scripts/plot_string takes several reports; plotStringReport one.
      std::string cmd = "/usr/bin/python3 '" + std::string(VISFORM_SOURCE_DIR) + "/scripts/plot_string' '" + plot + "'";
      for (std::size_t i = 0; i < jsons.size(); ++i)
        cmd += " '" + fs::path(runs[i]).filename().string() + "=" + jsons[i] + "'";
      if (std::system(cmd.c_str()) != 0) {
        std::fprintf(stderr, "visform-string-report: plotting failed: %s\n", cmd.c_str());
        return 1;
      }
      std::printf("plot: %s\n", plot.c_str());
    }
    return 0;
  } catch (const core::InputError& e) {
    std::fprintf(stderr, "visform-string-report: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "visform-string-report: error: %s\n", e.what());
    return 1;
  }
}
