// visform-string-report: the string-stability report (metrics/string_report.hpp)
// of finished runs, from their run folders: scenario.yaml and the ground truth
// (trajectory.csv of visform-sim, ground_truth.csv of a swarm). For vision
// runs, which visform-sim --string cannot make; several folders give one plot.

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "visform/cli/program.hpp"
#include "visform/core/error.hpp"
#include "visform/metrics/run_log.hpp"
#include "visform/metrics/string_report.hpp"

using namespace visform;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
  cli::Program program(
      "visform-string-report",
      "visform-string-report: each link's peak and RMS error over its leader's, from run folders.\n"
      "Writes <run>/string.json; --plot draws every run's error against chain depth.");
  CLI::App& app = program.app();
  std::vector<std::string> runs;
  double from = 0.0;
  std::string plot;
  app.add_option("runs", runs, "run folders")->required()->check(CLI::ExistingDirectory);
  app.add_option("--from", from, "start of the window [s] (default 0)")->check(cli::nonNegative());
  app.add_option("--plot", plot, "PNG of error against chain depth for all the runs");
  return program.run(argc, argv, [&] {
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
        return cli::kExitFailure;
      }
      std::printf("plot: %s\n", plot.c_str());
    }
    return cli::kExitOk;
  });
}
