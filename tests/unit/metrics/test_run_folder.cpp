// Run folders: the one naming rule (libs/metrics and the swarm launcher's
// deploy/lib/visform_swarm/run.py must name the same folders) and the JSON
// files every program writes (docs/run-folder.md).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "visform/metrics/run_files.hpp"
#include "visform/metrics/run_folder.hpp"

using namespace visform;
namespace fs = std::filesystem;

namespace {

fs::path freshDir(const std::string& tag) {
  std::string tmpl = (fs::temp_directory_path() / ("visform-" + tag + "-XXXXXX")).string();
  if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  return tmpl;
}

std::string hex(const std::string& s) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (unsigned char c : s) {
    out += digits[c >> 4];
    out += digits[c & 15];
  }
  return out;
}

metrics::UtcTime at(std::time_t t) { return std::chrono::system_clock::from_time_t(t); }

// The launcher's default_run_dir(name, when, root) for every (name, time):
// one line each, in order.
std::vector<std::string> pythonRunDirs(const fs::path& root, const std::vector<std::string>& names,
                                       const std::vector<std::time_t>& times) {
  std::string args;
  for (const auto& n : names)
    for (std::time_t t : times) {
      // (appended piece by piece: GCC 12 warns falsely on " " + std::string)
      args += ' ';
      args += hex(n);
      args += ':';
      args += std::to_string(t);
    }
  const std::string script =
      "import datetime, sys\n"
      "sys.path.insert(0, sys.argv[1])\n"
      "from visform_swarm.run import default_run_dir\n"
      "for a in sys.argv[3:]:\n"
      "    h, t = a.split(':')\n"
      "    name = bytes.fromhex(h).decode('utf-8', 'surrogateescape')\n"
      "    when = datetime.datetime.fromtimestamp(int(t), datetime.timezone.utc)\n"
      "    print(default_run_dir(name, when, sys.argv[2]))\n";
  const fs::path py = root / "names.py";
  std::ofstream(py) << script;
  const std::string cmd = "/usr/bin/python3 '" + py.string() + "' '" + VISFORM_SOURCE_DIR +
                          "/deploy/lib' '" + (root / "runs").string() + "'" + args;
  std::vector<std::string> lines;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return lines;
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  if (::pclose(p) != 0) return {};
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::set<std::string> keysOf(const nlohmann::json& j) {
  std::set<std::string> k;
  for (const auto& [key, value] : j.items()) k.insert(key);
  return k;
}

metrics::Summary aSummary() {
  metrics::Summary s;
  s.scenario = "demo";
  s.duration_s = 20.0;
  s.dt_s = 0.01;
  metrics::FollowerSummary f;
  f.id = 2;
  f.mode = "lf";
  f.leaders = {1};
  f.settle_time_s = 4.4;
  s.followers.push_back(f);
  return s;
}

}  // namespace

TEST(RunFolder, TheNameIsTheScenarioAndTheUtcSecond) {
  EXPECT_EQ(metrics::runFolderName("demo", at(1700000000)), "demo-20231114T221320Z");
  EXPECT_EQ(metrics::runFolderName("", at(0)), "run-19700101T000000Z");
  // Not a path: every byte outside [A-Za-z0-9._-] becomes '_' (é is two).
  EXPECT_EQ(metrics::runFolderName("d\xc3\xa9 mo/../x", at(0)), "d___mo_.._x-19700101T000000Z");
}

TEST(RunFolder, TheLauncherNamesTheSameFoldersAsTheLibrary) {
  const fs::path root = freshDir("run-names");
  const std::vector<std::string> names = {"demo", "seven", "", "d\xc3\xa9 mo/../x", "a b\tc",
                                          "thesis-lf3.line_psfb"};
  const std::vector<std::time_t> times = {0, 951782400 /* 2000-02-29 */, 1700000000,
                                          4102444799 /* 2099-12-31 23:59:59 */};
  // Two runs of demo already took the first names of one second.
  fs::create_directories(root / "runs" / metrics::runFolderName("demo", at(1700000000)));
  fs::create_directories(root / "runs" / (metrics::runFolderName("demo", at(1700000000)) + "-2"));
  const std::vector<std::string> python = pythonRunDirs(root, names, times);
  ASSERT_EQ(python.size(), names.size() * times.size()) << "python3 or the launcher failed";
  std::size_t k = 0;
  for (const auto& n : names)
    for (std::time_t t : times) {
      const std::string cpp = metrics::defaultRunFolder(n, at(t), (root / "runs").string());
      EXPECT_EQ(python[k++], cpp) << "name '" << n << "', time " << t;
    }
  EXPECT_EQ(metrics::defaultRunFolder("demo", at(1700000000), (root / "runs").string()),
            (root / "runs" / "demo-20231114T221320Z-3").string());
  fs::remove_all(root);
}

TEST(RunFolder, RunsStartedInTheSameSecondGetFoldersOfTheirOwn) {
  const fs::path root = freshDir("run-claim");
  const fs::path cwd = fs::current_path();
  fs::current_path(root);
  std::set<std::string> made;
  for (int k = 0; k < 3; ++k) made.insert(metrics::makeRunFolder("", "demo"));
  fs::current_path(cwd);
  EXPECT_EQ(made.size(), 3U);
  for (const auto& d : made) {
    EXPECT_TRUE(fs::is_directory(root / d)) << d;
    EXPECT_EQ(d.rfind("runs/demo-", 0), 0U) << d;
  }
  // A folder asked for is used as it is, made with its parents.
  const fs::path asked = root / "a" / "b";
  EXPECT_EQ(metrics::makeRunFolder(asked.string(), "demo"), asked.string());
  EXPECT_TRUE(fs::is_directory(asked));
  fs::remove_all(root);
}

TEST(RunFiles, EveryProgramsSummaryHasTheSameKeys) {
  metrics::RunInfo sim;
  sim.tool = "visform-sim";
  sim.mode = "ideal";
  sim.measure = "ideal";
  metrics::RunInfo world = sim;
  world.tool = "visform-world";
  world.mode = "lockstep";
  world.measure = "vision";
  metrics::RunOutcome drawn;
  drawn.frames = metrics::RunOutcome::Frames{10, 20, 0};
  drawn.interrupted_at_s = 3.0;
  drawn.wall_time_s = 2.0;
  const auto a = metrics::summaryJson(sim, aSummary(), {});
  const auto b = metrics::summaryJson(world, aSummary(), drawn);
  EXPECT_EQ(keysOf(a), keysOf(b));
  EXPECT_TRUE(a["frames_whole"].is_null() && a["interrupted_at_s"].is_null());
  EXPECT_TRUE(a["real_time_factor"].is_null()) << "no wall time: no real-time factor";
  EXPECT_EQ(b["frames_windowed"], 20);
  EXPECT_EQ(b["measure"], "vision");
  EXPECT_EQ(b["tool"], "visform-world");
  EXPECT_DOUBLE_EQ(b["real_time_factor"].get<double>(), 10.0);
  EXPECT_EQ(a["followers"][0]["settle_time_s"], 4.4);
}

TEST(RunFiles, TheFolderHasItsFilesInTheSchema) {
  const fs::path root = freshDir("run-files");
  metrics::RunInfo info;
  info.tool = "visform-world";
  info.scenario = "demo";
  info.mode = "realtime";
  info.measure = "oracle";
  info.note = "ORACLE";
  const metrics::RunFolder folder((root / "run").string(), info);
  const auto run = nlohmann::json::parse(slurp(root / "run" / "run.json"));
  EXPECT_EQ(run["tool"], "visform-world");
  EXPECT_EQ(run["note"], "ORACLE");
  EXPECT_TRUE(run["camera_period"].is_null());
  EXPECT_EQ(run["started_utc"].get<std::string>().size(), 20U);  // yyyy-mm-ddThh:mm:ssZ

  metrics::RunStatus st;
  st.state = metrics::RunState::Failed;
  st.alive = {1};
  st.dead = {2, 3};
  st.error = "services not up";
  folder.writeStatus(st);
  const auto status = nlohmann::json::parse(slurp(root / "run" / "status.json"));
  EXPECT_EQ(status["state"], "failed");
  EXPECT_EQ(status["dead"], nlohmann::json::array({2, 3}));
  EXPECT_EQ(status["error"], "services not up");
  EXPECT_FALSE(fs::exists(root / "run" / "status.json.tmp"));

  folder.writeEvents({{1.5, "dead", {3}, "no cmd_vel for t=1.500 s within 2.0 s"}});
  const auto events = nlohmann::json::parse(slurp(root / "run" / "events.json"))["events"];
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0]["kind"], "dead");
  EXPECT_EQ(events[0]["robots"], nlohmann::json::array({3}));
  EXPECT_DOUBLE_EQ(events[0]["t"].get<double>(), 1.5);

  folder.writeSummary(aSummary(), {});
  const auto summary = nlohmann::json::parse(slurp(root / "run" / "summary.json"));
  EXPECT_EQ(summary["mode"], "realtime");
  EXPECT_EQ(summary["measure"], "oracle");
  EXPECT_EQ(summary["scenario"], "demo");
  fs::remove_all(root);
}
