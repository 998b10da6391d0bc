#include "visform/metrics/run_folder.hpp"

#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>

#include "visform/core/error.hpp"

namespace visform::metrics {

std::string makeRunFolder(const std::string& requested, const std::string& scenario_name) {
  std::string dir = requested;
  if (dir.empty()) {
    // Naming a folder after the wall clock is the one wall-clock read here; it
    // does not touch any result.
    const std::time_t now = std::time(nullptr);
    char stamp[32];
    std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%S", std::gmtime(&now));
    dir = "runs/" + scenario_name + "-" + stamp;
  }
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw core::Error("cannot create run folder " + dir + ": " + ec.message());
  return dir;
}

bool plotRunFolder(const std::string& dir) {
  const char* env = std::getenv("VISFORM_PLOT_SCRIPT");
  const std::string script = env ? env : std::string(VISFORM_SOURCE_DIR) + "/scripts/plot_run";
  if (!std::filesystem::exists(script)) {
    std::cerr << "visform: no plots: " << script << " not found (set VISFORM_PLOT_SCRIPT)\n";
    return false;
  }
  // Debian's interpreter has python3-matplotlib (scripts/setup); a python3 first
  // on PATH (pyenv, venv) may not.
  const std::string python =
      std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string cmd = python + " '" + script + "' '" + dir + "' > '" + dir + "/plot.log' 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    std::cerr << "visform: plotting failed, see " << dir << "/plot.log\n";
    return false;
  }
  return true;
}

}  // namespace visform::metrics
