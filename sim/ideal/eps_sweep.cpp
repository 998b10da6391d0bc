// visform-eps-sweep: settle time of a scenario's followers against the HGO's
// epsilon, for several measurement periods (docs/tools.md, docs/formations.md).
// It shows the sampled-data trap: with held measurements a very small epsilon
// re-converges to each held sample and estimates rates of about zero.

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include "ideal_sim.hpp"
#include "visform/cli/program.hpp"
#include "visform/core/error.hpp"
#include "visform/metrics/run_folder.hpp"
#include "visform/metrics/summary.hpp"

using namespace visform;

int main(int argc, char** argv) {
  cli::Program program("visform-eps-sweep",
                       "visform-eps-sweep: follower settle time vs the high-gain observer's "
                       "epsilon\nfor several measurement periods; writes eps_sweep.csv and "
                       "eps_sweep.png.");
  CLI::App& app = program.app();
  std::string scenario_path, out;
  std::vector<double> eps = {0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1};
  std::vector<double> periods = {0.01, 0.03};
  bool no_plots = false;
  app.add_option("scenario", scenario_path, "scenario YAML (its followers' laws become OFB)")->required();
  app.add_option("--eps", eps, "epsilons to try")->delimiter(',')->check(cli::positive());
  app.add_option("--periods", periods, "measurement periods [s] (multiples of time.dt)")
      ->delimiter(',')
      ->check(cli::positive());
  app.add_option("--out", out, "output folder (default: runs/<scenario>-eps-sweep-<time>)");
  app.add_flag("--no-plots", no_plots, "skip eps_sweep.png");
  return program.run(argc, argv, [&] {
    const auto base = scenario::loadScenario(scenario_path);
    for (double p : periods) {
      const double r = p / base.time.dt;
      if (!(p > 0) || std::abs(r - std::round(r)) > 1e-6)
        throw core::InputError("--periods: " + std::to_string(p) + " is not a multiple of time.dt");
    }
    const std::string dir = metrics::makeRunFolder(out, base.name + "-eps-sweep");
    std::ofstream csv(dir + "/eps_sweep.csv");
    csv << "measurement_period_s,eps,worst_settle_time_s,worst_rms_e1,worst_rms_e2\n";
    std::printf("%-10s %-8s %14s %12s %12s\n", "period_s", "eps", "worst_settle_s", "worst_rms_e1",
                "worst_rms_e2");
    for (double p : periods) {
      for (double e : eps) {
        auto sc = base;
        sc.time.measurement_period = p;
        for (auto& r : sc.robots) {
          r.law.kind = control::LawKind::Ofb;
          r.law.hgo_eps = e;
        }
        const auto run = sim::runIdeal(sc);
        const auto s = metrics::summarize(sc, run.trajectory, run.errors);
        double worst = 0, rms1 = 0, rms2 = 0;
        for (const auto& f : s.followers) {
          worst = std::max(worst, f.settle_time_s.value_or(std::numeric_limits<double>::infinity()));
          rms1 = std::max(rms1, f.rms_last5s[0]);
          rms2 = std::max(rms2, f.rms_last5s[1]);
        }
        char settle[32];
        if (std::isfinite(worst)) std::snprintf(settle, sizeof settle, "%.2f", worst);
        else std::snprintf(settle, sizeof settle, "never");
        std::printf("%-10.3f %-8.4f %14s %12.4f %12.4f\n", p, e, settle, rms1, rms2);
        csv << p << ',' << e << ',' << (std::isfinite(worst) ? settle : "") << ',' << rms1 << ','
            << rms2 << '\n';
      }
    }
    csv.close();
    if (!no_plots) {
      const std::string cmd = "/usr/bin/python3 '" + std::string(VISFORM_SOURCE_DIR) +
                              "/scripts/plot_eps_sweep' '" + dir + "' >/dev/null 2>&1";
      if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "visform-eps-sweep: plotting failed\n");
    }
    std::printf("results: %s\n", dir.c_str());
    return cli::kExitOk;
  });
}
