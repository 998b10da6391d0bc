// visform-world run alone, as a user would: without the robots' services,
// and with command lines that make no sense.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

// Its own domain (see test_world_service.cpp for the others): nothing answers here.
constexpr int kDomain = 229;

struct Result {
  int exit_code = -1;
  std::string out, err;
  double wall_s = 0.0;
};

std::string readFile(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// visform-world <args> run in `cwd`, stdout and stderr apart.
Result runWorld(const fs::path& cwd, const std::string& args) {
  const std::string cmd = "cd '" + cwd.string() + "' && VISFORM_DOMAIN=" +
                          std::to_string(kDomain) + " '" + VISFORM_BINARY_DIR +
                          "/bin/visform-world' " + args + " >out.txt 2>err.txt";
  const auto t0 = std::chrono::steady_clock::now();
  const int status = std::system(cmd.c_str());
  Result r;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readFile(cwd / "out.txt");
  r.err = readFile(cwd / "err.txt");
  return r;
}

fs::path freshDir(const std::string& tag) {
  std::string tmpl = (fs::temp_directory_path() / ("visform-" + tag + "-XXXXXX")).string();
  if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  return tmpl;
}

const std::string kScenario =
    std::string(VISFORM_SOURCE_DIR) + "/tests/integration/world/three.yaml";

std::vector<fs::path> runFolders(const fs::path& cwd) {
  std::vector<fs::path> out;
  if (fs::exists(cwd / "runs"))
    for (const auto& e : fs::directory_iterator(cwd / "runs")) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST(WorldAlone, WithoutServicesItGivesUpOnceForAllRobotsAndFails) {
  const fs::path cwd = freshDir("world-alone");
  // Twice: the default run folders are time-stamped and never overwritten.
  for (int k = 0; k < 2; ++k) {
    const Result r = runWorld(cwd, "'" + kScenario + "' --measure oracle --startup-timeout 2");
    EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
    // One start-up wait for every robot together, not a timeout per robot in turn.
    EXPECT_LT(r.wall_s, 2.0 + 8.0) << r.out;
    EXPECT_EQ(r.err,
              "visform-world: services not up within 2.0 s: robot1 (controller), robot2 "
              "(controller), robot3 (controller) (start them first: visform-controller / "
              "visform-vision --robot K, or deploy/swarm up)\n");
  }
  const auto folders = runFolders(cwd);
  ASSERT_EQ(folders.size(), 2U);
  const std::regex name(R"(world-three-\d{8}T\d{6}Z(-2)?)");
  for (const auto& f : folders) {
    EXPECT_TRUE(std::regex_match(f.filename().string(), name)) << f;
    const auto status = nlohmann::json::parse(readFile(f / "status.json"));
    EXPECT_EQ(status["state"], "failed");
    EXPECT_NE(status["error"].get<std::string>().find("robot2 (controller)"), std::string::npos);
    EXPECT_EQ(nlohmann::json::parse(readFile(f / "run.json"))["tool"], "visform-world");
  }
  fs::remove_all(cwd);
}

TEST(WorldAlone, WithVisionItNamesTheMissingVisionServicesToo) {
  const fs::path cwd = freshDir("world-alone-vision");
  const Result r = runWorld(cwd, "'" + kScenario + "' --out run --startup-timeout 1");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("robot1 (controller), robot2 (controller, vision), robot3 (controller, "
                       "vision)"),
            std::string::npos)
      << r.err;
  fs::remove_all(cwd);
}

TEST(WorldCli, NonsensicalTimeoutsAreRejectedWithOneLineAndExitCode2) {
  const fs::path cwd = freshDir("world-cli");
  for (const std::string bad :
       {"--command-timeout -1", "--command-timeout 0", "--command-timeout nan",
        "--command-timeout inf", "--command-timeout 1e9", "--command-timeout abc",
        "--startup-timeout -5", "--startup-timeout 0", "--mode fast", "--no-such-flag"}) {
    const Result r = runWorld(cwd, "'" + kScenario + "' " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << bad << ": " << r.err;
    EXPECT_EQ(r.err.rfind("visform-world: ", 0), 0U) << bad << ": " << r.err;
    const std::string flag = bad.substr(0, bad.find(' '));
    EXPECT_NE(r.err.find(flag), std::string::npos) << bad << ": the line names the flag: " << r.err;
  }
  EXPECT_TRUE(runFolders(cwd).empty()) << "a rejected command line makes no run folder";
  fs::remove_all(cwd);
}
