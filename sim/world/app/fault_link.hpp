#pragma once
// The world's link to the launcher for faults (docs/architecture.md §3,
// "Faults"): two pipes the launcher opens and passes to the world
// (--fault-fds R,W), one JSON object a line each way. The world sends each
// process fault when its clock reaches it and, in lockstep, holds the tick
// until the launcher answers, so the fault lands on the same tick every run;
// the launcher sends what happened outside the schedule (a process that
// ended, `swarm kill|...|chaos`). Also faults.jsonl, the run's fault log:
// one JSON object a line, flushed per line (a killed world loses none).

#include <chrono>
#include <deque>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace visform::world {

class FaultLink {
 public:
  // fds: the launcher's pipes (read, write); none: faults the launcher would
  // carry out are logged as skipped.
  FaultLink(std::optional<std::pair<int, int>> fds, const std::string& log_path);
  ~FaultLink();
  FaultLink(const FaultLink&) = delete;
  FaultLink& operator=(const FaultLink&) = delete;

  bool connected() const { return write_fd_ >= 0; }
  // Sends a request and waits up to `timeout` for the answer with its "seq"
  // (other messages meanwhile are kept for poll()). nullopt: no answer.
  std::optional<nlohmann::json> request(nlohmann::json req, std::chrono::milliseconds timeout);
  // Sends without waiting (realtime): the answer comes through poll().
  int send(nlohmann::json req);
  // Messages from the launcher that have arrived, oldest first.
  std::vector<nlohmann::json> poll();

  // One line of faults.jsonl (wall_utc added).
  void record(nlohmann::json line);

 private:
  bool readSome(std::chrono::milliseconds timeout);
  void writeLine(const nlohmann::json& j);

  int read_fd_ = -1, write_fd_ = -1;
  int seq_ = 0;
  std::string buffer_;
  std::deque<nlohmann::json> inbox_;
  std::ofstream log_;
};

}  // namespace visform::world
