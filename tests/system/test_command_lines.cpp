// Every program in build/bin, given a bad command line as a user might type
// it: an unknown flag, a missing required option, a value out of range or
// not a number. Each must end with exit code 2 and exactly one line on
// stderr that names the program and what was wrong; --help must exit 0 and
// show the defaults.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "run_program.hpp"

namespace {

namespace fs = std::filesystem;

struct Outcome {
  int exit_code = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Runs build/bin/<program> <args> in a fresh folder (whatever it writes
// lands there), stdout and stderr apart, killed after 30 s.
Outcome run(const std::string& program, const std::string& args) {
  const fs::path dir = freshTempDir("cmdline-" + program);
  const std::string cmd = "cd '" + dir.string() + "' && timeout -k 5 30 " + binPath(program) +
                          " " + args + " >out.txt 2>err.txt";
  const int status = std::system(cmd.c_str());
  Outcome r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(dir / "out.txt");
  r.err = slurp(dir / "err.txt");
  fs::remove_all(dir);
  return r;
}

const std::string kScenario = sourcePath("deploy/scenarios/demo.yaml");

struct BadLine {
  std::string what;     // for the test's name
  std::string args;     // the command line after the program
  std::string expect;   // the stderr line names this
};

struct ProgramCase {
  std::string program;
  std::vector<BadLine> bad;  // an unknown flag always; missing / out of range where it has one
  std::string help_default;  // --help shows this default ("" = it has no option with one)
};

// One entry per program of build/bin (ProgramTable.CoversEveryProgram checks that).
std::vector<ProgramCase> allPrograms() {
  const std::string& S = kScenario;
  return {
      {"visform-sim",
       {{"unknown_flag", S + " --no-such-flag", "--no-such-flag"},
        {"missing_scenario", "--no-plots", "scenario"}},
       ""},
      {"visform-string-report",
       {{"unknown_flag", "/tmp --no-such-flag", "--no-such-flag"},
        {"missing_runs", "--from 1", "runs"},
        {"from_out_of_range", "/tmp --from=-1", "--from"}},
       ""},
      {"visform-eps-sweep",
       {{"unknown_flag", S + " --no-such-flag", "--no-such-flag"},
        {"missing_scenario", "--no-plots", "scenario"},
        {"eps_out_of_range", S + " --eps 0.01,0", "--eps"},
        {"eps_not_a_number", S + " --eps abc", "--eps"},
        {"periods_out_of_range", S + " --periods=-0.01", "--periods"}},
       "(default: [0.001,0.002,0.005,0.01,0.02,0.05,0.1])"},
      {"visform-scenario-info",
       {{"unknown_flag", S + " --no-such-flag", "--no-such-flag"},
        {"missing_scenario", "", "scenario"}},
       ""},
      {"visform-world",
       {{"unknown_flag", S + " --no-such-flag", "--no-such-flag"},
        {"missing_scenario", "--measure oracle", "scenario"},
        {"command_timeout_out_of_range", S + " --command-timeout=-1", "--command-timeout"},
        {"startup_timeout_out_of_range", S + " --startup-timeout 0", "--startup-timeout"},
        {"startup_timeout_not_a_number", S + " --startup-timeout soon", "--startup-timeout"},
        {"startup_stall_negative", S + " --startup-stall=-1", "--startup-stall"},
        {"measure_not_a_choice", S + " --measure guess", "--measure"}},
       "(default: 30)"},
      {"visform-vision",
       {{"unknown_flag", "--robot 2 " + S + " --no-such-flag", "--no-such-flag"},
        {"missing_robot", S, "--robot"},
        {"robot_out_of_range", "--robot=-1 " + S, "--robot"},
        {"robot_not_in_scenario", "--robot 99 " + S, "robot 99"},
        {"robot_not_a_number", "--robot two " + S, "--robot"}},
       ""},
      {"visform-controller",
       {{"unknown_flag", "--robot 2 " + S + " --no-such-flag", "--no-such-flag"},
        {"missing_robot", S, "--robot"},
        {"robot_out_of_range", "--robot=-1 " + S, "--robot"},
        {"robot_not_in_scenario", "--robot 99 " + S, "robot 99"},
        {"observation_timeout_out_of_range", "--robot 2 --observation-timeout 0 " + S,
         "--observation-timeout"}},
       "(default: the scenario's world.command_timeout + 11"},
      {"visform-markers",
       {{"unknown_flag", "--robot 1 --no-such-flag", "--no-such-flag"},
        {"missing_robot", "--dpi 300", "--robot"},
        {"dpi_out_of_range", "--robot 1 --dpi 5", "--dpi"},
        {"dpi_not_a_number", "--robot 1 --dpi many", "--dpi"},
        {"robot_out_of_range", "--robot 9999", "--robot 9999"}},
       "(default: 300)"},
      {"visform-render-snapshot",
       {{"unknown_flag", "--robot 1,1.5,0,0 --no-such-flag", "--no-such-flag"},
        {"missing_robot", "--width 320", "--robot"},
        {"hfov_out_of_range", "--robot 1,1.5,0,0 --hfov 500", "--hfov"},
        {"width_not_a_number", "--robot 1,1.5,0,0 --width wide", "--width"},
        {"robot_not_a_pose", "--robot 1,1.5", "--robot"}},
       "(default: snapshot.png)"},
      {"visform-render-bench",
       {{"unknown_flag", "--no-such-flag", "--no-such-flag"},
        {"frames_out_of_range", "--frames 0", "--frames"},
        {"frames_not_a_number", "--frames some", "--frames"}},
       "(default: 200)"},
      {"visform-detect",
       {{"unknown_flag", "frame.png --no-such-flag", "--no-such-flag"},
        {"missing_input", "--fov 60", "input"},
        {"fov_out_of_range", "frame.png --fov 500", "--fov"},
        {"max_frames_not_a_number", "frame.png --max-frames all", "--max-frames"},
        {"max_frames_out_of_range", "frame.png --max-frames 0", "--max-frames"},
        {"method_not_a_choice", "frame.png --method best", "--method"}},
       "(default: lowe)"},
      {"visform-audit",
       {{"unknown_flag", "--out audit.json --no-such-flag", "--no-such-flag"},
        {"missing_out", "--duration 1", "--out"},
        {"domain_out_of_range", "--out audit.json --domain 999", "--domain"},
        {"duration_out_of_range", "--out audit.json --duration=-1", "--duration"}},
       "(default: 0)"},
      {"visform-permissions",
       {{"unknown_flag", "governance --no-such-flag", "--no-such-flag"},
        {"missing_subcommand", "", "subcommand"},
        {"missing_name", "permissions --subject CN=x --not-before 2026-01-01T00:00:00 --not-after "
                         "2027-01-01T00:00:00", "--name"},
        {"protection_not_a_choice", "governance --protection shout", "--protection"},
        {"name_without_grant", "permissions --name robots --subject CN=x --not-before 2026-01-01T00:00:00 "
                               "--not-after 2027-01-01T00:00:00", "robots"}},
       ""},
      {"visform-vision-bench",
       {{"unknown_flag", "--no-such-flag", "--no-such-flag"},
        {"frames_out_of_range", "--frames 0", "--frames"},
        {"seed_not_a_number", "--seed lucky", "--seed"}},
       "(default: 2000)"},
  };
}

// The programs this build has (CMake's list; VISFORM_BENCHMARKS=OFF leaves the benches out).
std::set<std::string> builtPrograms() {
  std::set<std::string> built;
  std::istringstream list(VISFORM_PROGRAMS);
  for (std::string name; std::getline(list, name, ',');) built.insert(name);
  return built;
}

std::vector<ProgramCase> programs() {
  const auto built = builtPrograms();
  std::vector<ProgramCase> out;
  for (auto& p : allPrograms())
    if (built.count(p.program)) out.push_back(std::move(p));
  return out;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

struct Param {
  std::string program;
  BadLine bad;
};

std::vector<Param> badLines() {
  std::vector<Param> out;
  for (const auto& p : programs())
    for (const auto& b : p.bad) out.push_back({p.program, b});
  return out;
}

std::string testName(const std::string& program, const std::string& what) {
  std::string n = program.substr(std::string("visform-").size()) + "_" + what;
  std::replace(n.begin(), n.end(), '-', '_');
  return n;
}

// Readable test parameters in gtest's and ctest's output.
void PrintTo(const Param& p, std::ostream* os) { *os << p.program << " " << p.bad.args; }
void PrintTo(const ProgramCase& p, std::ostream* os) { *os << p.program << " --help"; }

class BadCommandLine : public ::testing::TestWithParam<Param> {};

TEST_P(BadCommandLine, ExitsTwoWithOneLineThatSaysWhy) {
  const Param& p = GetParam();
  const Outcome r = run(p.program, p.bad.args);
  const std::string shown = p.program + " " + p.bad.args + "\nstdout: " + r.out + "\nstderr: " + r.err;
  EXPECT_EQ(r.exit_code, 2) << shown;
  const auto err = lines(r.err);
  ASSERT_EQ(err.size(), 1u) << shown;
  EXPECT_EQ(err[0].rfind(p.program + ": ", 0), 0u) << "names the program: " << shown;
  EXPECT_NE(err[0].find(p.bad.expect), std::string::npos) << "names the cause: " << shown;
  EXPECT_EQ(r.out, "") << shown;
}

INSTANTIATE_TEST_SUITE_P(EveryProgram, BadCommandLine, ::testing::ValuesIn(badLines()),
                         [](const auto& param_info) {
                           return testName(param_info.param.program, param_info.param.bad.what);
                         });

class Help : public ::testing::TestWithParam<ProgramCase> {};

TEST_P(Help, ExitsZeroAndShowsTheDefaults) {
  const ProgramCase& p = GetParam();
  const Outcome r = run(p.program, "--help");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("Usage: " + p.program), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--help"), std::string::npos) << r.out;
  if (!p.help_default.empty()) {
    EXPECT_NE(r.out.find(p.help_default), std::string::npos) << r.out;
  }
}

INSTANTIATE_TEST_SUITE_P(EveryProgram, Help, ::testing::ValuesIn(programs()),
                         [](const auto& param_info) { return testName(param_info.param.program, "help"); });

// The table above is the list of programs: every file in build/bin has an
// entry, and every program CMake builds (VISFORM_PROGRAMS) is in build/bin.
TEST(ProgramTable, CoversEveryProgram) {
  std::set<std::string> table;
  for (const auto& p : allPrograms()) table.insert(p.program);
  std::set<std::string> bin;
  for (const auto& e : fs::directory_iterator(std::string(VISFORM_BINARY_DIR) + "/bin"))
    if (e.is_regular_file()) bin.insert(e.path().filename().string());
  EXPECT_EQ(bin, builtPrograms()) << "build/bin holds what CMake builds";
  for (const auto& name : bin) EXPECT_TRUE(table.count(name)) << name << " has no entry above";
  EXPECT_GE(bin.size(), 10u);
}

}  // namespace
