// visform-scenario-info --check as a user runs it (docs/tools.md, "visform-scenario-info").

#include <fstream>

#include <gtest/gtest.h>

#include "run_program.hpp"

namespace {

std::string write(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// A chain of two on the outside of a circle of turn rate w.
std::string withW(const std::string& w) {
  return "time: {dt: 0.01, duration: 20}\n"
         "defaults: {d: 0.1, vmax: 1.6, wmax: 11.5}\n"
         "robots:\n"
         "  - {id: 1, pose: [0, 0, 0], speed: 1.0, trajectory: {type: circle, v: 1.0, w: " + w + "}}\n"
         "  - {id: 2, pose: [-1.5, -1.4, 0], speed: 1.0, follow: {leader: 1, ell: 2.0, alpha_deg: 45}}\n"
         "  - {id: 3, pose: [-3, -2.8, 0], speed: 1.0, follow: {leader: 2, ell: 2.0, alpha_deg: 45}}\n";
}

}  // namespace

TEST(FeasibilityCli, NamesEachFollowerBeyondItsLimitsAndFails) {
  const std::string dir = freshTempDir("check-cli");
  const auto bad = runProgram(binPath("visform-scenario-info") + " --check " + write(dir, "bad.yaml", withW("0.5")));
  EXPECT_EQ(bad.exit_code, 3) << bad.output;
  EXPECT_NE(bad.output.find("robot 2 needs 1.85 m/s on its circle of radius 3.69 m; vmax 1.6"), std::string::npos)
      << bad.output;
  EXPECT_NE(bad.output.find("robot 3 needs 2.65 m/s on its circle of radius 5.30 m; vmax 1.6"), std::string::npos)
      << bad.output;
  EXPECT_NE(bad.output.find("INFEASIBLE"), std::string::npos) << bad.output;
  const auto good = runProgram(binPath("visform-scenario-info") + " --check " + write(dir, "good.yaml", withW("0.1")));
  EXPECT_EQ(good.exit_code, 0) << good.output;
  EXPECT_NE(good.output.find("every spec is feasible"), std::string::npos) << good.output;
  EXPECT_EQ(good.output.find("needs"), std::string::npos) << good.output;
  // Without --check: the JSON line, whatever the feasibility.
  const auto info = runProgram(binPath("visform-scenario-info") + " " + dir + "/bad.yaml");
  EXPECT_EQ(info.exit_code, 0) << info.output;
  EXPECT_EQ(info.output.rfind("{", 0), 0u) << info.output;
  // A broken file is an input error (exit 2), not an infeasible one.
  const auto broken = runProgram(binPath("visform-scenario-info") + " --check " +
                                 write(dir, "broken.yaml", "robots: 3\n"));
  EXPECT_EQ(broken.exit_code, 2) << broken.output;
}
