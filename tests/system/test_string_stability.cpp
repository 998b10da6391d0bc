// String stability under ideal sensing (README, "Deep formations"): the
// bench's 20-robot two-chain formation, every law with and without
// law.string, through scripts/string_bench; and the shipped deep formations
// behind turning leaders, through visform-sim.

#include <filesystem>
#include <fstream>
#include <map>

#include <gtest/gtest.h>

#include "run_program.hpp"

namespace fs = std::filesystem;

TEST(StringStability, BenchFormationErrorsDoNotGrowDownTheChainsWithLawString) {
  const std::string out = freshTempDir("string-bench");
  const auto r = runProgram("/usr/bin/python3 " + sourcePath("scripts/string_bench") + " --build " +
                            binPath("..") + " --out " + out + " --json " + out + "/bench.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = readJson(out + "/bench.json");
  ASSERT_EQ(j["runs"].size(), 12u);  // {line, circle} x {psfb, rsfb, ofb} x {thesis, string}
  for (const auto& run : j["runs"]) {
    const std::string who = run["case"].get<std::string>() + " " + run["law"].get<std::string>() +
                            (run["string"].get<bool>() ? "+string" : "");
    ASSERT_FALSE(run["worst_peak_ratio"].is_null()) << who;
    const double ratio = run["worst_peak_ratio"].get<double>();
    const double deepest = run["peak_deepest_m"].get<double>();
    if (run["string"].get<bool>()) {
      // Each link passes its leader's error on at most a few percent larger
      // (the excess a zero-steady-error law cannot avoid, string_reference.hpp);
      // the tenth robot of a chain stays within the settle band.
      EXPECT_LE(ratio, 1.04) << who;
      EXPECT_LT(deepest, 0.06) << who;
      EXPECT_LT(run["max_abs_w"].get<double>(), 0.1) << who;
    } else {
      // The rigid spec: each link amplifies, the rear breaks away with |omega| at its bound.
      EXPECT_GT(ratio, 3.0) << who;
      EXPECT_GT(deepest, 1.0) << who;
    }
  }
  EXPECT_TRUE(fs::exists(out + "/string-line.png"));
  EXPECT_TRUE(fs::exists(out + "/string-circle.png"));
  fs::remove_all(out);
}

// With drives that track velocity commands as the world's do (their lag is
// what made a first version of law.string oscillate at depth 1 under vision).
TEST(StringStability, HoldsWithTheWorldsDrive) {
  const std::string out = freshTempDir("string-bench-drive");
  const auto r = runProgram("/usr/bin/python3 " + sourcePath("scripts/string_bench") + " --build " +
                            binPath("..") + " --laws ofb --drive-gain 100 --out " + out + " --json " + out +
                            "/bench.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = readJson(out + "/bench.json");
  ASSERT_EQ(j["runs"].size(), 4u);
  for (const auto& run : j["runs"]) {
    if (!run["string"].get<bool>()) continue;
    EXPECT_LE(run["worst_peak_ratio"].get<double>(), 1.07) << run["case"];
    EXPECT_LT(run["peak_deepest_m"].get<double>(), 0.08) << run["case"];
    EXPECT_LT(run["max_abs_w"].get<double>(), 0.1) << run["case"];
  }
  fs::remove_all(out);
}

class DeepFormation : public ::testing::TestWithParam<std::string> {};

TEST_P(DeepFormation, FeasibleAndInTheBandBehindATurningLeader) {
  const std::string path = sourcePath("deploy/scenarios/" + GetParam() + ".yaml");
  const auto check = runProgram(binPath("visform-scenario-info") + " --check " + path);
  EXPECT_EQ(check.exit_code, 0) << check.output;
  const std::string out = freshTempDir("deep-" + GetParam());
  // The world's drive (velocity loop, gain 100).
  const auto r = runProgram(binPath("visform-sim") + " --no-plots -q --drive-gain 100 --out " + out + " " + path);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = readJson(out + "/summary.json");
  int deepest = 0;
  for (const auto& f : j["followers"]) {
    const std::string who = GetParam() + " robot " + std::to_string(f["id"].get<int>());
    ASSERT_FALSE(f["in_band_fraction"].is_null()) << who << " never settled";
    EXPECT_GE(f["in_band_fraction"].get<double>(), 0.99) << who;
    EXPECT_LT(f["rms_after_settle"][1].get<double>(), 0.03) << who;
    deepest = std::max(deepest, f["chain_depth"].get<int>());
  }
  EXPECT_GE(deepest, GetParam().rfind("column", 0) == 0 ? 10 : 5);
  EXPECT_EQ(j["collisions"].get<int>(), 0);
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(Shipped, DeepFormation,
                         ::testing::Values("column10-waypoints", "column10-profile", "wedge11-waypoints",
                                           "wedge11-profile"),
                         [](const auto& param_info) {
                           std::string n = param_info.param;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

TEST(StringStability, ReportOfARunFolderIsTheSimulatorsOwn) {
  const std::string dir = freshTempDir("string-report");
  const std::string scenario = dir + "/chain.yaml";
  {
    std::ofstream f(scenario);
    f << "time: {dt: 0.01, duration: 10, measurement_period: 0.03}\n"
         "defaults: {d: 0.1, law: {type: ofb, hgo: {eps: 0.1}}}\n"
         "robots:\n"
         "  - {id: 1, pose: [0, 0, 0], speed: 0.5, trajectory: {type: circle, v: 0.5, w: 0.1}}\n"
         "  - {id: 2, pose: [-1.1, 0, 0], speed: 0.5, follow: {leader: 1, ell: 1.0, alpha: 0}}\n"
         "  - {id: 3, pose: [-2.2, 0, 0], speed: 0.5, follow: {leader: 2, ell: 1.0, alpha: 0}}\n"
         "  - {id: 4, pose: [-3.3, 0, 0], speed: 0.5, follow: {leader: 3, ell: 1.0, alpha: 0}}\n";
  }
  const auto sim = runProgram(binPath("visform-sim") + " --string --no-plots -q --out " + dir + "/run " + scenario);
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const auto own = readJson(dir + "/run/string.json");
  fs::remove(dir + "/run/string.json");
  const auto rep = runProgram(binPath("visform-string-report") + " " + dir + "/run --plot " + dir + "/p.png");
  ASSERT_EQ(rep.exit_code, 0) << rep.output;
  const auto again = readJson(dir + "/run/string.json");
  ASSERT_FALSE(own["worst_peak_ratio"].is_null());
  // From the CSV the run folder holds (printed to 9 digits): the same ratios.
  EXPECT_NEAR(again["worst_peak_ratio"].get<double>(), own["worst_peak_ratio"].get<double>(), 1e-6);
  EXPECT_EQ(again["links"].size(), 3u);
  EXPECT_NE(rep.output.find("worst link: peak ratio"), std::string::npos) << rep.output;
  EXPECT_TRUE(fs::exists(dir + "/p.png"));
  // A folder that is no run folder: one line, exit 2.
  fs::create_directories(dir + "/empty");
  const auto bad = runProgram(binPath("visform-string-report") + " " + dir + "/empty");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("scenario.yaml"), std::string::npos) << bad.output;
  fs::remove_all(dir);
}
