#include "visform/metrics/run_folder.hpp"

#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>

#include "visform/core/error.hpp"

namespace visform::metrics {

namespace fs = std::filesystem;

namespace {

bool allowed(unsigned char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' ||
         c == '_' || c == '-';
}

std::string candidate(const std::string& root, const std::string& name, int n) {
  const std::string leaf = n == 1 ? name : name + "-" + std::to_string(n);
  return root.empty() ? leaf : (fs::path(root) / leaf).string();
}

}  // namespace

std::string runFolderName(const std::string& scenario, UtcTime when) {
  std::string name = scenario.empty() ? "run" : scenario;
  for (char& c : name)
    if (!allowed(static_cast<unsigned char>(c))) c = '_';
  const std::time_t t = std::chrono::system_clock::to_time_t(when);
  std::tm utc{};
  gmtime_r(&t, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &utc);
  return name + "-" + stamp;
}

std::string defaultRunFolder(const std::string& scenario, UtcTime when, const std::string& root) {
  const std::string name = runFolderName(scenario, when);
  for (int n = 1;; ++n) {
    const std::string path = candidate(root, name, n);
    std::error_code ec;
    if (!fs::exists(path, ec)) return path;
  }
}

std::string makeRunFolder(const std::string& requested, const std::string& scenario) {
  std::error_code ec;
  if (!requested.empty()) {
    fs::create_directories(requested, ec);
    if (ec) throw core::Error("cannot create run folder " + requested + ": " + ec.message());
    return requested;
  }
  // Naming a folder after the wall clock is the one wall-clock read here; it
  // does not touch any result.
  const std::string root = "runs";
  const std::string name = runFolderName(scenario, std::chrono::system_clock::now());
  fs::create_directories(root, ec);
  if (ec) throw core::Error("cannot create " + root + ": " + ec.message());
  for (int n = 1;; ++n) {
    const std::string path = candidate(root, name, n);
    // create_directory is false for a folder that exists: the next name.
    if (fs::create_directory(path, ec)) return path;
    if (ec) throw core::Error("cannot create run folder " + path + ": " + ec.message());
  }
}

bool plotRunFolder(const std::string& dir) {
  const char* env = std::getenv("VISFORM_PLOT_SCRIPT");
  const std::string script = env ? env : std::string(VISFORM_SOURCE_DIR) + "/scripts/plot_run";
  if (!fs::exists(script)) {
    std::cerr << "visform: no plots: " << script << " not found (set VISFORM_PLOT_SCRIPT)\n";
    return false;
  }
  // Debian's interpreter has python3-matplotlib (scripts/setup); a python3 first
  // on PATH (pyenv, venv) may not.
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string cmd = python + " '" + script + "' '" + dir + "' > '" + dir + "/plot.log' 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    std::cerr << "visform: plotting failed, see " << dir << "/plot.log\n";
    return false;
  }
  return true;
}

}  // namespace visform::metrics
