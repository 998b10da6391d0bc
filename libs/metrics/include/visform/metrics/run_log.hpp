#pragma once
// What happened in a run, robot by robot and tick by tick, and the CSV files
// of a run folder (trajectory.csv / ground_truth.csv, errors.csv).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "visform/scenario/scenario.hpp"

namespace visform::metrics {

struct RobotSample {
  double x = 0.0, y = 0.0, theta = 0.0, v = 0.0, w = 0.0;
  bool alive = true;
};

// rows[n][r] is robot ids[r] at time t[n].
struct TrajectoryLog {
  std::vector<int> ids;
  std::vector<double> t;
  std::vector<std::vector<RobotSample>> rows;

  void append(double time, std::vector<RobotSample> row);
  std::size_t indexOf(int id) const;  // throws core::Error for an unknown id
};

// Spec errors e = s_d − s of every follower (lf: ell [m], alpha [rad]; 2lf: both
// ell [m]) computed from true poses with the follower's camera offset d.
struct ErrorLog {
  std::vector<int> followers;                  // in topological order
  std::vector<std::vector<Eigen::Vector2d>> e;  // e[n][f]
};

Eigen::Vector2d specError(const scenario::Scenario& sc, int follower,
                          const std::vector<RobotSample>& row, const std::vector<int>& ids);
ErrorLog computeErrors(const scenario::Scenario& sc, const TrajectoryLog& log);

// Columns: t, then x_<id>, y_<id>, theta_<id>, v_<id>, w_<id> (and alive_<id> when
// with_alive) for every robot.
void writeTrajectoryCsv(const std::string& path, const TrajectoryLog& log, bool with_alive = false);
TrajectoryLog readTrajectoryCsv(const std::string& path);
// Columns: t, then e1_<id>, e2_<id> for every follower.
void writeErrorsCsv(const std::string& path, const TrajectoryLog& log, const ErrorLog& errors);

}  // namespace visform::metrics
