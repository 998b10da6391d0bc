// The world's fault link when the launcher is gone (killed, even by SIGKILL):
// its pipe has no reader any more, and a request must come back unanswered
// (the world goes on and ends its run) instead of SIGPIPE ending the world
// with its ground truth unflushed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "fault_link.hpp"

TEST(FaultLink, ARequestToALauncherThatIsGoneComesBackUnanswered) {
  int to_world[2], to_launcher[2];
  ASSERT_EQ(::pipe(to_world), 0);
  ASSERT_EQ(::pipe(to_launcher), 0);
  const std::string log =
      (std::filesystem::temp_directory_path() / ("visform-fault-link-" + std::to_string(::getpid()))).string();
  {
    visform::world::FaultLink link(std::make_pair(to_world[0], to_launcher[1]), log);
    ::close(to_launcher[0]);  // the launcher died: no reader
    ::close(to_world[1]);
    EXPECT_TRUE(link.connected());
    const auto answer = link.request({{"type", "fault"}, {"target", "robot2/vision"}}, std::chrono::milliseconds(200));
    EXPECT_FALSE(answer.has_value());
    EXPECT_FALSE(link.connected());  // no more process faults
  }
  std::filesystem::remove(log);
}
