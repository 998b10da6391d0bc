// cli::Program: the exit-code rule and the one line on stderr, without
// running a program (the system test runs every program in build/bin).
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "visform/cli/program.hpp"
#include "visform/core/error.hpp"

namespace visform::cli {
namespace {

struct Ended {
  int code = -1;
  std::string out, err;
  bool ran = false;
};

// Runs a program "visform-test" with --dpi (in [30, 4800], default 300),
// --rate (> 0), a required --robot, and `body`.
Ended runWith(std::vector<std::string> args, const std::function<int()>& body = [] { return 0; }) {
  Program program("visform-test", "a test program");
  double dpi = 300.0, rate = 1.0;
  int robot = 0;
  program.app().add_option("--dpi", dpi, "print resolution")->check(inRange(30, 4800));
  program.app().add_option("--rate", rate, "how fast")->check(positive());
  program.app().add_option("--robot", robot, "robot id")->required()->check(nonNegative());
  args.insert(args.begin(), "visform-test");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  Ended e;
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  e.code = program.run(static_cast<int>(argv.size()), argv.data(), [&] {
    e.ran = true;
    return body();
  });
  e.err = ::testing::internal::GetCapturedStderr();
  e.out = ::testing::internal::GetCapturedStdout();
  return e;
}

TEST(Program, RunsTheBodyAndReturnsItsCode) {
  const Ended e = runWith({"--robot", "3"}, [] { return 7; });
  EXPECT_TRUE(e.ran);
  EXPECT_EQ(e.code, 7);
  EXPECT_EQ(e.err, "");
}

TEST(Program, BadCommandLinesExitTwoWithOneLine) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"--robot", "1", "--bogus"}, "visform-test: --bogus: unknown option"},
      {{"--dpi", "300"}, "visform-test: --robot is required"},
      {{"--robot", "1", "--dpi", "5"}, "visform-test: --dpi: 5 is not in [30, 4800]"},
      {{"--robot", "1", "--dpi", "many"}, "visform-test: --dpi: 'many' is not a number"},
      {{"--robot", "1", "--rate", "0"}, "visform-test: --rate: 0 is not > 0"},
      {{"--robot=-2"}, "visform-test: --robot: -2 is not >= 0"},
      {{"--robot", "1.5"}, "visform-test: --robot: '1.5' is not a valid value"},
  };
  for (const auto& [args, line] : cases) {
    const Ended e = runWith(args);
    EXPECT_FALSE(e.ran) << line;
    EXPECT_EQ(e.code, kExitUsage) << line;
    EXPECT_EQ(e.err, line + " (visform-test --help lists the options)\n");
    EXPECT_EQ(e.out, "");
  }
}

TEST(Program, HelpExitsZeroAndShowsDefaults) {
  const Ended e = runWith({"--help"});
  EXPECT_FALSE(e.ran);
  EXPECT_EQ(e.code, kExitOk);
  EXPECT_EQ(e.err, "");
  EXPECT_NE(e.out.find("print resolution (default: 300)"), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("--dpi FLOAT:in [30, 4800]"), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("--rate FLOAT:POSITIVE"), std::string::npos) << e.out;
  EXPECT_EQ(e.out.find("robot id (default"), std::string::npos) << "a required option has none";
}

TEST(Program, InputErrorsExitTwoOtherErrorsTheFailureCode) {
  Ended e = runWith({"--robot", "1"}, []() -> int {
    throw core::InputError("a.yaml:3: robots[0].id: missing (required)");
  });
  EXPECT_EQ(e.code, kExitUsage);
  EXPECT_EQ(e.err, "visform-test: a.yaml:3: robots[0].id: missing (required)\n");
  e = runWith({"--robot", "1"}, []() -> int { throw std::runtime_error("disk full\nreally"); });
  EXPECT_EQ(e.code, kExitFailure);
  EXPECT_EQ(e.err, "visform-test: error: disk full; really\n") << "one line";
}

TEST(Program, AProgramChoosesItsFailureCode) {
  Program program("visform-audit-like", "");
  std::vector<std::string> args{"x"};
  std::vector<char*> argv{args[0].data()};
  ::testing::internal::CaptureStderr();
  const int code = program.run(
      1, argv.data(), []() -> int { throw std::runtime_error("no DDS"); }, 3);
  ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, 3);
}

TEST(OneLine, JoinsLines) {
  EXPECT_EQ(oneLine("a\nb\r\n\nc\n"), "a; b; c");
  EXPECT_EQ(oneLine("plain"), "plain");
}

}  // namespace
}  // namespace visform::cli
