// cli::addRobotServiceOptions: the options visform-controller and
// visform-vision share, and how --mode falls back to the scenario's.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "visform/cli/robot_service.hpp"

namespace visform::cli {
namespace {

RobotServiceArgs parse(std::vector<std::string> args) {
  CLI::App app("test");
  RobotServiceArgs parsed;
  addRobotServiceOptions(app, parsed);
  std::reverse(args.begin(), args.end());  // CLI11 takes them last first
  app.parse(args);
  return parsed;
}

TEST(RobotServiceArgs, ReadsTheRobotTheScenarioAndTheMode) {
  const auto a = parse({"--robot", "3", "s.yaml", "--mode", "realtime"});
  EXPECT_EQ(a.robot, 3);
  EXPECT_EQ(a.scenario_path, "s.yaml");
  EXPECT_FALSE(a.lockstep("lockstep")) << "--mode wins over the scenario's";
}

TEST(RobotServiceArgs, WithoutModeTheScenariosWorldModeDecides) {
  const auto a = parse({"--robot", "0", "s.yaml"});
  EXPECT_TRUE(a.mode.empty());
  EXPECT_TRUE(a.lockstep("lockstep"));
  EXPECT_FALSE(a.lockstep("realtime"));
}

TEST(RobotServiceArgs, RobotAndScenarioAreRequiredAndTheModeIsChecked) {
  EXPECT_THROW(parse({"s.yaml"}), CLI::RequiredError);
  EXPECT_THROW(parse({"--robot", "1"}), CLI::RequiredError);
  EXPECT_THROW(parse({"--robot", "-1", "s.yaml"}), CLI::ValidationError);
  EXPECT_THROW(parse({"--robot", "1", "s.yaml", "--mode", "fast"}), CLI::ValidationError);
}

}  // namespace
}  // namespace visform::cli
