#pragma once
// A robot service process (visform-controller, visform-vision) started by a
// test that plays the world: `<bin> --robot K <scenario>` in DDS domain
// `domain`; SIGTERM (SIGKILL after 5 s) on stop() or destruction.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

namespace visform::test {

class ServiceProcess {
 public:
  ServiceProcess(const std::string& program, int robot, const std::string& scenario, int domain) {
    const std::string bin = std::string(VISFORM_BINARY_DIR) + "/bin/" + program;
    const std::string path = std::string(VISFORM_SOURCE_DIR) + "/" + scenario;
    const std::string d = std::to_string(domain), k = std::to_string(robot);
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setenv("VISFORM_DOMAIN", d.c_str(), 1);
      ::execl(bin.c_str(), bin.c_str(), "--robot", k.c_str(), path.c_str(), nullptr);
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
    int status = 0;
    for (int i = 0; i < 500; ++i) {
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        return exit_code_;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, &status, 0);
    exit_code_ = 137;
    return exit_code_;
  }
  bool started() const { return pid_ > 0; }

 private:
  pid_t pid_ = -1;
  int exit_code_ = -1;
};

}  // namespace visform::test
