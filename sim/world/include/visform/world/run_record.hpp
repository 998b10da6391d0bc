#pragma once
// The world's own record of a run: ground_truth.csv (one row per control
// tick: t, then per robot x, y, theta, v, w, alive) and the line world.log
// gives an event. The JSON files of the run folder are libs/metrics'
// (run_files.hpp).

#include <fstream>
#include <string>
#include <vector>

#include "visform/world/world.hpp"

namespace visform::world {

class GroundTruthCsv {
 public:
  // Columns: t, then for each id: x_<id>, y_<id>, theta_<id>, v_<id>, w_<id>, alive_<id>
  // (the layout of metrics::writeTrajectoryCsv with alive columns).
  GroundTruthCsv(const std::string& path, const std::vector<int>& ids);
  ~GroundTruthCsv();
  GroundTruthCsv(const GroundTruthCsv&) = delete;
  GroundTruthCsv& operator=(const GroundTruthCsv&) = delete;
  void write(double t, const std::vector<RobotTruth>& robots);
  void flush();

 private:
  // Rows are kept here and handed to the file whole (one write of whole
  // rows per flush), so a world that dies between flushes (SIGKILL, an
  // abort) leaves a file of whole rows: the stream's own buffer would cut
  // a row wherever it filled up.
  static constexpr std::size_t kFlushAt = 64 * 1024;  // [bytes] of rows held at most
  std::string pending_;
  std::ofstream out_;
  std::string path_;
};

// One human-readable line, as world.log has it.
std::string describe(const Event& e);

}  // namespace visform::world
