// core::writeFileAtomically: the real name holds the old whole file or the new
// whole file, never a part (a writer that stops midway leaves the old one).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "visform/core/atomic_file.hpp"
#include "visform/core/error.hpp"

namespace fs = std::filesystem;
using visform::core::writeFileAtomically;

namespace {
std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

struct AtomicFile : ::testing::Test {
  fs::path dir = fs::temp_directory_path() / ("visform-atomic-" + std::to_string(::getpid()));
  void SetUp() override { fs::create_directories(dir); }
  void TearDown() override { fs::remove_all(dir); }
};
}  // namespace

TEST_F(AtomicFile, WritesTheWholeContentAndLeavesNoTemporary) {
  const fs::path p = dir / "a.csv";
  writeFileAtomically(p.string(), [](std::ostream& f) { f << "t,x\n" << 0.1234567891 << ",2\n"; });
  EXPECT_EQ(slurp(p), "t,x\n0.123456789,2\n");  // precision 9
  EXPECT_FALSE(fs::exists(dir / "a.csv.tmp"));
}

TEST_F(AtomicFile, AWriterStoppedMidwayLeavesTheOldFileWhole) {
  const fs::path p = dir / "b.csv";
  writeFileAtomically(p.string(), [](std::ostream& f) { f << "old\n"; });
  EXPECT_THROW(writeFileAtomically(p.string(),
                                   [](std::ostream& f) {
                                     f << "half a li";
                                     throw std::runtime_error("stopped");
                                   }),
               std::runtime_error);
  EXPECT_EQ(slurp(p), "old\n");
}

TEST_F(AtomicFile, AnUnwritableFolderIsAnErrorNamingTheFile) {
  const std::string p = (dir / "missing" / "c.csv").string();
  try {
    writeFileAtomically(p, [](std::ostream& f) { f << "x\n"; });
    FAIL() << "no error";
  } catch (const visform::core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("c.csv"), std::string::npos) << e.what();
  }
}
