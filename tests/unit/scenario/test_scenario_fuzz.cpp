// The scenario loader on many mutated scenarios: every one either loads into a
// scenario that holds the loader's promises or is refused with a core::InputError
// of the form `file:line: field: reason` — never another exception, a crash,
// a hang (ctest's timeout) or silent nonsense. Mutations are drawn from a
// seeded core::Rng over every shipped scenario, a bounded number per file.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>
#include <vector>

#include "visform/core/error.hpp"
#include "visform/core/rng.hpp"
#include "visform/scenario/scenario.hpp"

using namespace visform;

namespace {

namespace fs = std::filesystem;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::string::size_type from = 0;
  while (from <= text.size()) {
    const auto nl = text.find('\n', from);
    out.push_back(text.substr(from, nl == std::string::npos ? std::string::npos : nl - from));
    if (nl == std::string::npos) break;
    from = nl + 1;
  }
  return out;
}

std::string join(const std::vector<std::string>& ls) {
  std::string out;
  for (const auto& l : ls) out += l + "\n";
  return out;
}

// Values that have broken loaders before: extremes, non-numbers, wrong types.
const std::vector<std::string> kValues = {
    "1e308", "-1e308", "0", "-1", "1e-320", ".nan", ".inf", "-.inf", "abc", "[]", "{}",
    "[1, 2]", "~", "''", "0x10", "99999999999999999999", "2.5", "true", "!!binary AAAA", "*x"};

std::string mutate(const std::string& text, core::Rng& rng) {
  std::vector<std::string> ls = lines(text);
  if (ls.empty()) return text;
  // An index below n.
  auto pick = [&rng](std::size_t n) { return static_cast<std::size_t>(rng.uniformInt(0, static_cast<int>(n) - 1)); };
  const int n_edits = rng.uniformInt(1, 3);
  for (int e = 0; e < n_edits && !ls.empty(); ++e) {
    const std::size_t i = pick(ls.size());
    switch (rng.uniformInt(0, 6)) {
      case 0:  // drop a line
        ls.erase(ls.begin() + static_cast<std::ptrdiff_t>(i));
        break;
      case 1:  // repeat a line (a key given twice, a robot twice)
        ls.insert(ls.begin() + static_cast<std::ptrdiff_t>(i), ls[i]);
        break;
      case 2: {  // replace a number with a bad value
        static const std::regex number(R"(-?[0-9]+(\.[0-9]*)?([eE][-+]?[0-9]+)?)");
        std::smatch m;
        if (std::regex_search(ls[i], m, number)) {
          ls[i] = m.prefix().str() + kValues[pick(kValues.size())] + m.suffix().str();
        }
        break;
      }
      case 3:  // cut a line short
        ls[i] = ls[i].substr(0, pick(ls[i].size() + 1));
        break;
      case 4:  // shift its indentation
        ls[i] = rng.uniformInt(0, 1) == 0 ? "  " + ls[i] : ls[i].substr(ls[i].empty() ? 0 : 1);
        break;
      case 5:  // swap two lines
        std::swap(ls[i], ls[pick(ls.size())]);
        break;
      default: {  // a stray character
        const char chars[] = ":-[]{}#&*!|>'\"%@`,?";
        ls[i].insert(pick(ls[i].size() + 1), 1, chars[pick(sizeof(chars) - 1)]);
      }
    }
  }
  return join(ls);
}

// What a loaded scenario promises every program.
void expectSane(const scenario::Scenario& sc, const std::string& what) {
  EXPECT_TRUE(std::isfinite(sc.time.dt) && sc.time.dt > 0) << what;
  EXPECT_TRUE(std::isfinite(sc.time.duration) && sc.time.duration >= sc.time.dt) << what;
  EXPECT_LE(sc.time.duration / sc.time.dt, scenario::kMaxTicks) << what;
  EXPECT_FALSE(sc.robots.empty()) << what;
  for (const auto& r : sc.robots) {
    EXPECT_TRUE(r.pose.isFinite()) << what;
    EXPECT_NE(r.isLeader(), r.follow.has_value()) << what;
    EXPECT_TRUE(std::isfinite(r.limits.vmax) && r.limits.vmax > 0) << what;
  }
  // Every robot in the topological order once: the graph is acyclic.
  EXPECT_EQ(sc.graph.topologicalOrder().size(), sc.robots.size()) << what;
}

std::vector<fs::path> shippedScenarios() {
  std::vector<fs::path> out;
  for (const char* dir : {"deploy/scenarios", "tests/integration/world"})
    for (const auto& e : fs::recursive_directory_iterator(fs::path(VISFORM_SOURCE_DIR) / dir))
      if (e.path().extension() == ".yaml") out.push_back(e.path());
  return out;
}

TEST(ScenarioFuzz, MutatedScenariosLoadSanelyOrFailWithFileLineFieldReason) {
  const std::vector<fs::path> files = shippedScenarios();
  ASSERT_GE(files.size(), 10u) << "no scenarios found under " << VISFORM_SOURCE_DIR;
  const std::regex error_form(R"(^m\.yaml:[0-9]+: .+: .+)");
  core::Rng rng(20261220);
  int loaded = 0, refused = 0;
  constexpr int kPerFile = 400;
  for (const auto& f : files) {
    std::ifstream in(f);
    const std::string original((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_NO_THROW(scenario::parseScenario(original, "m.yaml")) << f;
    for (int k = 0; k < kPerFile; ++k) {
      const std::string text = mutate(original, rng);
      const std::string what = f.filename().string() + " mutation " + std::to_string(k) + ":\n" + text;
      try {
        expectSane(scenario::parseScenario(text, "m.yaml"), what);
        ++loaded;
      } catch (const core::InputError& e) {
        EXPECT_TRUE(std::regex_search(std::string(e.what()), error_form)) << e.what() << "\n" << what;
        ++refused;
      } catch (const std::exception& e) {
        ADD_FAILURE() << "not an InputError: " << e.what() << "\n" << what;
      }
      if (HasFailure()) return;  // one reproducer is enough
    }
  }
  // Both outcomes occur: the mutations reach past the parser into the checks.
  EXPECT_GT(loaded, 100);
  EXPECT_GT(refused, 1000);
  std::cout << files.size() << " scenarios, " << loaded << " mutations loaded, " << refused
            << " refused\n";
}

}  // namespace
