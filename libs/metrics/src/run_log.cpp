#include "visform/metrics/run_log.hpp"

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "visform/core/angles.hpp"
#include "visform/core/atomic_file.hpp"
#include "visform/core/error.hpp"
#include "visform/model/polar_state.hpp"

namespace visform::metrics {

void TrajectoryLog::append(double time, std::vector<RobotSample> row) {
  t.push_back(time);
  rows.push_back(std::move(row));
}

std::size_t TrajectoryLog::indexOf(int id) const {
  for (std::size_t i = 0; i < ids.size(); ++i)
    if (ids[i] == id) return i;
  throw core::Error("trajectory has no robot " + std::to_string(id));
}

Eigen::Vector2d specError(const scenario::Scenario& sc, int follower,
                          const std::vector<RobotSample>& row, const std::vector<int>& ids) {
  auto pose = [&](int id) {
    for (std::size_t i = 0; i < ids.size(); ++i)
      if (ids[i] == id) return core::Pose2{row[i].x, row[i].y, row[i].theta};
    throw core::Error("no robot " + std::to_string(id) + " in the log");
  };
  const auto& r = sc.robot(follower);
  const auto& s = *r.follow;
  const double d = r.limits.d;
  const auto ik = model::leaderFollowerState(pose(s.leaders[0]), pose(follower), d);
  if (s.leaders.size() == 1) return {s.ell - ik.ell, core::angleDiff(s.second, ik.alpha)};
  const auto jk = model::leaderFollowerState(pose(s.leaders[1]), pose(follower), d);
  return {s.ell - ik.ell, s.second - jk.ell};
}

ErrorLog computeErrors(const scenario::Scenario& sc, const TrajectoryLog& log) {
  ErrorLog out;
  out.followers = sc.followers();
  out.e.reserve(log.rows.size());
  for (const auto& row : log.rows) {
    std::vector<Eigen::Vector2d> e;
    for (int f : out.followers) e.push_back(specError(sc, f, row, log.ids));
    out.e.push_back(std::move(e));
  }
  return out;
}

void writeTrajectoryCsv(const std::string& path, const TrajectoryLog& log, bool with_alive) {
  core::writeFileAtomically(path, [&](std::ostream& f) {
    f << "t";
    for (int id : log.ids) {
      for (const char* c : {"x", "y", "theta", "v", "w"}) f << ',' << c << '_' << id;
      if (with_alive) f << ",alive_" << id;
    }
    f << '\n';
    for (std::size_t n = 0; n < log.t.size(); ++n) {
      f << log.t[n];
      for (const auto& s : log.rows[n]) {
        f << ',' << s.x << ',' << s.y << ',' << s.theta << ',' << s.v << ',' << s.w;
        if (with_alive) f << ',' << (s.alive ? 1 : 0);
      }
      f << '\n';
    }
  });
}

TrajectoryLog readTrajectoryCsv(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw core::InputError(path + ": cannot open");
  std::string line;
  if (!std::getline(f, line)) throw core::InputError(path + ": empty file");
  std::vector<std::string> cols;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cols.push_back(c);
  }
  if (cols.empty() || cols[0] != "t") throw core::InputError(path + ":1: first column must be t");
  TrajectoryLog log;
  struct Col { std::size_t robot; int field; };
  std::vector<Col> map(cols.size());
  std::map<int, std::size_t> index;
  for (std::size_t i = 1; i < cols.size(); ++i) {
    const auto us = cols[i].rfind('_');
    if (us == std::string::npos) throw core::InputError(path + ":1: bad column " + cols[i]);
    const std::string name = cols[i].substr(0, us);
    const int id = std::stoi(cols[i].substr(us + 1));
    if (!index.count(id)) {
      index[id] = log.ids.size();
      log.ids.push_back(id);
    }
    static const std::map<std::string, int> fields{{"x", 0}, {"y", 1}, {"theta", 2},
                                                   {"v", 3}, {"w", 4}, {"alive", 5}};
    const auto it = fields.find(name);
    map[i] = {index[id], it == fields.end() ? -1 : it->second};
  }
  int lineno = 1;
  while (std::getline(f, line)) {
    ++lineno;
    if (line.empty()) continue;
    std::vector<RobotSample> row(log.ids.size());
    std::stringstream ss(line);
    std::string c;
    double t = 0;
    for (std::size_t i = 0; std::getline(ss, c, ','); ++i) {
      if (i >= cols.size()) throw core::InputError(path + ":" + std::to_string(lineno) + ": too many columns");
      const double v = std::strtod(c.c_str(), nullptr);
      if (i == 0) {
        t = v;
        continue;
      }
      auto& s = row[map[i].robot];
      switch (map[i].field) {
        case 0: s.x = v; break;
        case 1: s.y = v; break;
        case 2: s.theta = v; break;
        case 3: s.v = v; break;
        case 4: s.w = v; break;
        case 5: s.alive = v != 0; break;
        default: break;
      }
    }
    log.append(t, std::move(row));
  }
  return log;
}

void writeErrorsCsv(const std::string& path, const TrajectoryLog& log, const ErrorLog& errors) {
  core::writeFileAtomically(path, [&](std::ostream& f) {
    f << "t";
    for (int id : errors.followers) f << ",e1_" << id << ",e2_" << id;
    f << '\n';
    for (std::size_t n = 0; n < errors.e.size(); ++n) {
      f << log.t[n];
      for (const auto& e : errors.e[n]) f << ',' << e[0] << ',' << e[1];
      f << '\n';
    }
  });
}

}  // namespace visform::metrics
