// Every shipped §5.5 scenario, run through visform-sim, meets the acceptance
// bounds of the thesis reproduction (docs/formations.md, "Chapter 5 with ideal sensing").

#include <algorithm>
#include <filesystem>

#include <gtest/gtest.h>

#include "run_program.hpp"

namespace fs = std::filesystem;

namespace {
std::vector<std::string> thesisScenarios() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(sourcePath("deploy/scenarios/thesis")))
    if (e.path().extension() == ".yaml") out.push_back(e.path().stem().string());
  std::sort(out.begin(), out.end());
  return out;
}

nlohmann::json simulate(const std::string& name) {
  const std::string out = freshTempDir("thesis-" + name);
  const auto r = runProgram(binPath("visform-sim") + " --no-plots -q --out " + out + " " +
                            sourcePath("deploy/scenarios/thesis/" + name + ".yaml"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  auto j = readJson(out + "/summary.json");
  fs::remove_all(out);
  return j;
}

class ThesisScenario : public ::testing::TestWithParam<std::string> {};

TEST_P(ThesisScenario, SettlesWithinBounds) {
  const std::string name = GetParam();
  const auto j = simulate(name);
  ASSERT_TRUE(j.is_object()) << name;
  const bool seven = name.rfind("seven", 0) == 0;
  const double settle_limit = seven ? 20.0 : 8.0;
  for (const auto& f : j["followers"]) {
    const std::string who = name + " follower " + std::to_string(f["id"].get<int>());
    ASSERT_FALSE(f["settle_time_s"].is_null()) << who << " never settles";
    EXPECT_LE(f["settle_time_s"].get<double>(), settle_limit) << who;
    EXPECT_LT(f["rms_last5s"][0].get<double>(), 0.02) << who;
    EXPECT_LT(f["rms_last5s"][1].get<double>(), 0.02) << who;
    EXPECT_LE(f["max_abs_v"].get<double>(), 1.6 + 1e-9) << who;
    EXPECT_LE(f["max_abs_w"].get<double>(), 11.5 + 1e-9) << who;
  }
  EXPECT_GT(j["min_pair_distance_m"].get<double>(), 0.3) << name;
  EXPECT_EQ(j["collisions"].get<int>(), 0) << name;
}

INSTANTIATE_TEST_SUITE_P(Thesis, ThesisScenario, ::testing::ValuesIn(thesisScenarios()),
                         [](const auto& param_info) {
                           std::string n = param_info.param;
                           std::replace_if(n.begin(), n.end(), [](char c) { return !std::isalnum(c); }, '_');
                           return n;
                         });

// The epsilon trend of Figs 5.10–5.11 is asserted on the closed loop with
// unsaturated F, T in tests/unit/control/test_follower_lf.cpp.
}  // namespace
