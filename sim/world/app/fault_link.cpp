#include "fault_link.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <ctime>

#include "visform/core/error.hpp"

namespace visform::world {

namespace {

std::string utcNow() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t s = std::chrono::system_clock::to_time_t(now);
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&s, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  char out[80];
  std::snprintf(out, sizeof out, "%s.%03lldZ", buf, static_cast<long long>(ms));
  return out;
}

}  // namespace

FaultLink::FaultLink(std::optional<std::pair<int, int>> fds, const std::string& log_path) {
  if (fds) {
    read_fd_ = fds->first;
    write_fd_ = fds->second;
    if (fcntl(read_fd_, F_GETFD) < 0 || fcntl(write_fd_, F_GETFD) < 0)
      throw core::InputError("--fault-fds " + std::to_string(read_fd_) + "," +
                             std::to_string(write_fd_) + ": not open file descriptors");
    fcntl(read_fd_, F_SETFL, fcntl(read_fd_, F_GETFL) | O_NONBLOCK);
    fcntl(read_fd_, F_SETFD, FD_CLOEXEC);
    fcntl(write_fd_, F_SETFD, FD_CLOEXEC);
    // A launcher that died (even by SIGKILL) leaves this pipe without a
    // reader: a write would raise SIGPIPE, whose default action ends the
    // world at once, its ground truth unflushed and no end-of-run files.
    // writeLine takes the EPIPE instead.
    std::signal(SIGPIPE, SIG_IGN);
  }
  log_.open(log_path, std::ios::trunc);  // --out may be a folder used before
  if (!log_) throw core::Error("cannot write " + log_path);
}

FaultLink::~FaultLink() {
  if (read_fd_ >= 0) close(read_fd_);
  if (write_fd_ >= 0) close(write_fd_);
}

void FaultLink::writeLine(const nlohmann::json& j) {
  if (write_fd_ < 0) return;
  const std::string line = j.dump() + "\n";
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(write_fd_, line.data() + done, line.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {  // the launcher is gone: no more process faults
      close(write_fd_);
      write_fd_ = -1;
      return;
    }
    done += static_cast<std::size_t>(n);
  }
}

bool FaultLink::readSome(std::chrono::milliseconds timeout) {
  if (read_fd_ < 0) return false;
  pollfd p{read_fd_, POLLIN, 0};
  if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return false;
  char buf[4096];
  bool got = false;
  for (;;) {
    const ssize_t n = ::read(read_fd_, buf, sizeof buf);
    if (n > 0) {
      buffer_.append(buf, static_cast<std::size_t>(n));
      got = true;
      continue;
    }
    if (n == 0) {  // end of file: the launcher closed its end
      close(read_fd_);
      read_fd_ = -1;
    }
    break;
  }
  for (std::size_t nl; (nl = buffer_.find('\n')) != std::string::npos;) {
    const std::string line = buffer_.substr(0, nl);
    buffer_.erase(0, nl + 1);
    auto j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_discarded() && j.is_object()) inbox_.push_back(std::move(j));
  }
  return got;
}

int FaultLink::send(nlohmann::json req) {
  req["seq"] = ++seq_;
  writeLine(req);
  return seq_;
}

std::optional<nlohmann::json> FaultLink::request(nlohmann::json req,
                                                 std::chrono::milliseconds timeout) {
  const int seq = send(std::move(req));
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    for (auto it = inbox_.begin(); it != inbox_.end(); ++it)
      if (it->value("type", "") == "ack" && it->value("seq", -1) == seq) {
        nlohmann::json out = std::move(*it);
        inbox_.erase(it);
        return out;
      }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0 || read_fd_ < 0 || write_fd_ < 0) return std::nullopt;
    readSome(std::min(left, std::chrono::milliseconds(100)));
  }
}

std::vector<nlohmann::json> FaultLink::poll() {
  readSome(std::chrono::milliseconds(0));
  std::vector<nlohmann::json> out(std::make_move_iterator(inbox_.begin()),
                                  std::make_move_iterator(inbox_.end()));
  inbox_.clear();
  return out;
}

void FaultLink::record(nlohmann::json line) {
  line["wall_utc"] = utcNow();
  log_ << line.dump() << '\n';
  log_.flush();
}

}  // namespace visform::world
