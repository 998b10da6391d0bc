// visform-sim as a user runs it: bad scenarios get one clear line and exit 2.

#include <algorithm>
#include <filesystem>

#include <gtest/gtest.h>

#include "run_program.hpp"

namespace {
struct BadCase {
  const char* file;
  const char* expect;  // part of the one-line message
};

class BadScenario : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadScenario, OneClearMessageAndExitCode2) {
  const auto& c = GetParam();
  const std::string path = sourcePath(std::string("tests/data/bad/") + c.file);
  const auto r = runProgram(binPath("visform-sim") + " --no-plots --out " + freshTempDir("bad") +
                            " " + path);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_NE(r.output.find(path + ":"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(c.expect), std::string::npos) << r.output;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadScenario,
    ::testing::Values(BadCase{"missing_field.yaml", ":4: robots[1].follow.ell: missing (required)"},
                      BadCase{"unknown_key.yaml", ":4: robots[1].gains: unknown key"},
                      BadCase{"cyclic_graph.yaml", "cycle"},
                      BadCase{"three_leaders.yaml", "exactly 2 leaders, got 3"},
                      BadCase{"nan_gain.yaml", ":3: defaults.law.k[1]: must be a finite number"},
                      BadCase{"negative_dt.yaml", ":1: time.dt: must be > 0"},
                      BadCase{"not_yaml.yaml", "<yaml>"}),
    [](const auto& param_info) {
      std::string n = param_info.param.file;
      return n.substr(0, n.find('.'));
    });
}  // namespace

TEST(SimCli, MissingFileAndBadUsage) {
  auto r = runProgram(binPath("visform-sim") + " /nonexistent/scenario.yaml");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("cannot open"), std::string::npos) << r.output;
  r = runProgram(binPath("visform-sim"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = runProgram(binPath("visform-sim") + " --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("--out"), std::string::npos);
}

TEST(SimCli, WritesTheRunFolder) {
  const std::string out = freshTempDir("sim-run");
  const auto r = runProgram(binPath("visform-sim") + " --out " + out + " " +
                            sourcePath("deploy/scenarios/thesis/lf3-line-psfb-d0.1.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"trajectory.csv", "errors.csv", "summary.json", "scenario.yaml",
                        "trajectories.png", "errors.png", "velocities.png"})
    EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f << "\n" << r.output;
  const auto j = readJson(out + "/summary.json");
  ASSERT_TRUE(j.is_object());
  for (const char* k : {"scenario", "duration_s", "dt_s", "followers", "min_pair_distance_m", "collisions"})
    EXPECT_TRUE(j.contains(k)) << k;
  ASSERT_EQ(j["followers"].size(), 2u);
  for (const char* k : {"id", "mode", "leaders", "settle_time_s", "rms_last5s", "max_abs_v", "max_abs_w"})
    EXPECT_TRUE(j["followers"][0].contains(k)) << k;
  EXPECT_NE(r.output.find("run folder: " + out), std::string::npos);
}
