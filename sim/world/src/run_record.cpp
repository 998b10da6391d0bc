#include "visform/world/run_record.hpp"

#include <cstdio>
#include <sstream>

#include "visform/core/error.hpp"

namespace visform::world {

GroundTruthCsv::GroundTruthCsv(const std::string& path, const std::vector<int>& ids)
    : out_(path), path_(path) {
  if (!out_) throw core::Error("cannot write " + path);
  out_ << "t";
  for (int id : ids)
    for (const char* c : {"x", "y", "theta", "v", "w", "alive"}) out_ << ',' << c << '_' << id;
  out_ << '\n' << std::flush;
}

GroundTruthCsv::~GroundTruthCsv() {
  try {
    flush();
  } catch (const core::Error&) {
    // The file's own error was reported by the last write; nothing to add at exit.
  }
}

void GroundTruthCsv::write(double t, const std::vector<RobotTruth>& robots) {
  // %.17g round-trips doubles: two runs are identical iff their files are.
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", t);
  pending_ += buf;
  for (const auto& r : robots) {
    for (double x : {r.pose.x, r.pose.y, r.pose.theta, r.v, r.w}) {
      std::snprintf(buf, sizeof buf, ",%.17g", x);
      pending_ += buf;
    }
    pending_ += r.alive ? ",1" : ",0";
  }
  pending_ += '\n';
  if (pending_.size() >= kFlushAt) flush();
}

void GroundTruthCsv::flush() {
  out_.write(pending_.data(), static_cast<std::streamsize>(pending_.size()));
  out_.flush();
  pending_.clear();
  if (!out_) throw core::Error("write failed: " + path_);
}

std::string describe(const Event& e) {
  std::ostringstream s;
  s << "t=" << e.t << " " << e.kind;
  for (int id : e.robots) s << " robot" << id;
  if (!e.detail.empty()) s << ": " << e.detail;
  return s.str();
}

}  // namespace visform::world
