#include "run_program.hpp"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>
#include <unistd.h>

ProgramResult runProgram(const std::string& command_line) {
  ProgramResult r;
  FILE* p = popen((command_line + " 2>&1").c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

std::string binPath(const std::string& program) {
  return std::string(VISFORM_BINARY_DIR) + "/bin/" + program;
}

std::string sourcePath(const std::string& relative) {
  return std::string(VISFORM_SOURCE_DIR) + "/" + relative;
}

std::string freshTempDir(const std::string& tag) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("visform-" + tag + "-" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

nlohmann::json readJson(const std::string& path) {
  std::ifstream f(path);
  if (!f) return nullptr;
  return nlohmann::json::parse(f, nullptr, false);
}
