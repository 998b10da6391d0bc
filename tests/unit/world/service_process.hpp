#pragma once
// A robot service process (visform-controller, visform-vision) started by a
// test that plays the world: `<bin> --robot K <scenario>` in DDS domain
// `domain` (or any program of the build with given arguments, e.g. the world
// for a test that plays the robots); SIGTERM (SIGKILL after 5 s) on stop()
// or destruction.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

namespace visform::test {

class ServiceProcess {
 public:
  ServiceProcess(const std::string& program, int robot, const std::string& scenario, int domain)
      : ServiceProcess(program,
                       {"--robot", std::to_string(robot),
                        std::string(VISFORM_SOURCE_DIR) + "/" + scenario},
                       domain) {}
  // Any program of the build with these arguments (e.g. visform-world).
  ServiceProcess(const std::string& program, const std::vector<std::string>& args, int domain) {
    const std::string bin = std::string(VISFORM_BINARY_DIR) + "/bin/" + program;
    std::vector<char*> argv{const_cast<char*>(bin.c_str())};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const std::string d = std::to_string(domain);
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setenv("VISFORM_DOMAIN", d.c_str(), 1);
      ::execv(bin.c_str(), argv.data());
      ::_exit(127);
    }
  }
  ~ServiceProcess() {
    if (pid_ > 0 && exit_code_ < 0) stop();
  }
  ServiceProcess(const ServiceProcess&) = delete;
  ServiceProcess& operator=(const ServiceProcess&) = delete;
  // Its exit code (128 + signal if a signal ended it; 137 if it needed SIGKILL).
  int stop() {
    ::kill(pid_, SIGTERM);
    if (wait(std::chrono::milliseconds(5000)) >= 0) return exit_code_;
    ::kill(pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    exit_code_ = 137;
    return exit_code_;
  }
  // Waits for it to end by itself: its exit code, or -1 after `timeout`.
  int wait(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    int status = 0;
    for (;;) {  // looks once even with a zero timeout
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        return exit_code_;
      }
      if (std::chrono::steady_clock::now() >= deadline) return -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  bool started() const { return pid_ > 0; }

 private:
  pid_t pid_ = -1;
  int exit_code_ = -1;
};

}  // namespace visform::test
