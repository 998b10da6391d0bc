#pragma once
// What every visform program does with its command line and with the way it
// ends: one parser set-up (every default shown in --help), one exit-code
// rule, one format for the line that says why it stopped.
//
//   int main(int argc, char** argv) {
//     visform::cli::Program program("visform-foo", "what it does");
//     program.app().add_option("scenario", path, "scenario YAML file")->required();
//     return program.run(argc, argv, [&] { ...; return visform::cli::kExitOk; });
//   }

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace visform::cli {

// The exit codes of every visform program.
inline constexpr int kExitOk = 0;       // done; --help too
inline constexpr int kExitFailure = 1;  // ran and failed (a file it cannot write, DDS, ...)
inline constexpr int kExitUsage = 2;    // bad input: command line, scenario, input file

class Program {
 public:
  // name: as the user types it ("visform-sim"); it starts every line the
  // program prints on stderr about how it ended.
  Program(std::string name, const std::string& description);

  CLI::App& app() { return app_; }
  const std::string& name() const { return name_; }

  // Parses the command line, then runs `body`; returns the exit code:
  //   --help                 the help on stdout, kExitOk;
  //   a bad command line     "<name>: <reason> (<name> --help lists the options)", kExitUsage;
  //   core::InputError       "<name>: <what>", kExitUsage;
  //   any other exception    "<name>: error: <what>", failure_code;
  //   else                   what `body` returned.
  // Each message is one line on stderr. Threads the real-time watchdog
  // demoted (core/scheduling.hpp) are reported on stderr at the end.
  int run(int argc, char** argv, const std::function<int()>& body,
          int failure_code = kExitFailure);

  // The scheduling of a swarm process: lockstep is a throughput job,
  // core::useLockstepScheduling() (SCHED_BATCH or SCHED_FIFO), reported on
  // stderr unless it is the default "batch"; realtime leaves the policy
  // alone ("normal"). Returns what was applied, for the run's records.
  // Call from `body`, before any thread is started.
  std::string schedule(bool lockstep) const;

 private:
  std::string name_;
  CLI::App app_;
};

// Checks of a numeric option whose failure reads as one plain sentence
// ("--dpi: 5 is not in [30, 4800]", "--robot: 'two' is not a number"):
// app.add_option("--dpi", dpi, "...")->check(cli::inRange(30, 4800)).
CLI::Validator positive();     // > 0
CLI::Validator nonNegative();  // >= 0
CLI::Validator inRange(double lo, double hi);

// "<reason>" as one line: line breaks in `text` become "; ".
std::string oneLine(const std::string& text);

// CLI11's message for a bad command line in the words of the other checks
// ("--bogus: unknown option", "--seed: 'lucky' is not a number").
std::string usageMessage(const CLI::ParseError& e);

}  // namespace visform::cli
