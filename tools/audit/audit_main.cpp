// visform-audit: the isolation audit of docs/architecture.md §1. Joins the domain as
// participant "audit", reads DDS built-in discovery data, and reports every
// endpoint of a robot participant ("robot<k>/...") that is not on its own
// robot's topics or rt/clock (or is on ground truth, or outside partition
// robot<k>).
//
//   visform-audit --out audit.json [--duration S] [--domain D]
//
// Runs for --duration seconds (0: until SIGINT/SIGTERM), rewriting --out
// whenever discovery changes and once more at the end.
// Exit: 0 clean, 1 violations, 2 bad usage, 3 DDS or file error.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <set>

#include "discovery_monitor.hpp"
#include "visform/cli/program.hpp"
#include "visform/core/error.hpp"
#include "visform/dds/participant.hpp"
#include "visform/dds/shutdown_signal.hpp"

namespace visform::audit {
namespace {

// Exit codes beside cli::kExitOk and cli::kExitUsage: the verdict "violations"
// is 1, so "could not look" (DDS or file error) is 3.
constexpr int kExitViolations = 1;
constexpr int kExitFailure = 3;
constexpr auto kPoll = std::chrono::milliseconds(200);

void writeReport(const std::filesystem::path& out, const nlohmann::json& report) {
  const auto tmp = out.string() + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw core::Error("cannot write " + tmp);
    f << report.dump(2) << "\n";
  }
  std::filesystem::rename(tmp, out);  // readers never see a half-written file
}

void printNew(const std::vector<Violation>& all, std::set<std::string>& printed) {
  for (const auto& v : all) {
    const auto key = v.participant + "|" + v.topic + "|" + v.kind;
    if (printed.insert(key).second)
      std::cout << "VIOLATION " << v.participant << " " << v.kind << " on " << v.topic << ": " << v.reason
                << std::endl;
  }
}

}  // namespace

// Inside namespace visform: Fast DDS declares a global `namespace dds`, so
// `using namespace visform` would make `dds::` ambiguous.
int run(int argc, char** argv) {
  cli::Program program("visform-audit",
                       "visform-audit: isolation audit reading DDS discovery (docs/architecture.md §1)");
  CLI::App& app = program.app();
  std::string out;
  double duration = 0;
  std::optional<int> domain;
  app.add_option("--out", out, "JSON report file")->required();
  app.add_option("--duration", duration, "seconds to run; 0 = until SIGINT/SIGTERM")->check(cli::nonNegative());
  app.add_option("--domain", domain, "DDS domain id (default: VISFORM_DOMAIN or 42)")->check(cli::inRange(0, 232));
  return program.run(argc, argv, [&] {
    dds::ShutdownSignal shutdown;
    auto options = dds::namedOptions("audit", {});
    DiscoveryMonitor monitor(!options.security_dir.empty());
    if (domain) options.domain = *domain;
    std::set<std::string> printed;
    std::size_t written = static_cast<std::size_t>(-1);
    {
      dds::Participant participant(options, &monitor);
      std::cout << "visform-audit: domain " << participant.domain() << ", writing " << out << std::endl;
      const auto start = std::chrono::steady_clock::now();
      const auto end = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                   std::chrono::duration<double>(duration));
      while (!shutdown.waitFor(kPoll)) {
        if (monitor.events() != written) {
          written = monitor.events();
          printNew(monitor.violations(), printed);
          writeReport(out, monitor.report());
        }
        if (duration > 0 && std::chrono::steady_clock::now() >= end) break;
      }
    }  // participant gone: no more callbacks into the monitor
    const auto report = monitor.report();
    printNew(monitor.violations(), printed);
    writeReport(out, report);
    const bool clean = report["clean"].get<bool>();
    std::cout << "visform-audit: " << (clean ? "clean" : "VIOLATIONS") << ", " << report["participants"].size()
              << " participants, " << report["violations"].size() << " violations" << std::endl;
    return clean ? cli::kExitOk : kExitViolations;
  }, kExitFailure);
}

}  // namespace visform::audit

int main(int argc, char** argv) { return visform::audit::run(argc, argv); }
