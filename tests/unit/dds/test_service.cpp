// dds::StatusWriter and dds::serve, a service's main thread, with a status
// reader standing in for the launcher, in this process's own domain.
#include <gtest/gtest.h>

#include <visform/msg/ServiceStatusPubSubTypes.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "test_domain.hpp"
#include "test_match.hpp"
#include "visform/dds/participant.hpp"
#include "visform/dds/qos.hpp"
#include "visform/dds/service.hpp"
#include "visform/dds/time.hpp"
#include "visform/dds/topics.hpp"

namespace visform::dds {
namespace {

using std::chrono::milliseconds;
using StatusType = visform::msg::ServiceStatusPubSubType;

ParticipantOptions options(const std::string& name, int robot) {
  ParticipantOptions o = robotOptions(robot, name);
  o.domain = test::domain();
  o.profile_file.clear();
  return o;
}

TEST(Serve, WritesTheStatusEachPeriodThenShuttingDownAndStopsTheCallbacks) {
  Participant service(options("vision", 4));
  Participant launcher(options("launcher", 4));
  StatusWriter status(service, 4, "vision");
  auto reader = launcher.makeReader<StatusType>(topics::status(4), qos::status());
  // The first status (heartbeat 1) is written at once: a writer that has
  // not matched the reader yet would send it nothing.
  ASSERT_TRUE(test::matchedBothWays(status, reader, milliseconds(5000)));
  std::atomic<int> work_runs{0}, state_calls{0};
  bool stopped = false;
  Pump pump([&] { ++work_runs; });
  ShutdownSignal shutdown;
  // The launcher's side: three periodic samples, then a shutdown request,
  // then the last sample (the history holds one: it reads as they come).
  std::vector<visform::msg::ServiceStatus> got;
  std::thread launcher_side([&] {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (std::chrono::steady_clock::now() < give_up) {
      if (auto m = reader.waitForSample(milliseconds(100))) {
        got.push_back(*m);
        if (got.size() == 3) shutdown.request();
        if (m->message() == "shutting down") return;
      }
    }
    shutdown.request();
  });
  serve(
      pump, shutdown, status,
      [&] {
        ++state_calls;
        return ServiceState{1'500'000'000, "tracking", "fine"};
      },
      [&] { stopped = true; });
  launcher_side.join();
  EXPECT_TRUE(stopped);
  EXPECT_GE(work_runs.load(), 5) << "the main thread kicks the work every 100 ms";
  ASSERT_GE(got.size(), 4u) << "t = 0, 0.5, 1.0 s and the last one";
  EXPECT_EQ(static_cast<std::size_t>(state_calls.load()), got.size()) << "one sample per call";
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(got[k].robot(), 4u);
    EXPECT_EQ(got[k].service(), "vision");
    EXPECT_EQ(got[k].mode(), "tracking");
    EXPECT_EQ(toNanoseconds(got[k].stamp()), 1'500'000'000);
    EXPECT_EQ(got[k].heartbeat(), k + 1) << "one more per sample";
  }
  EXPECT_EQ(got.front().message(), "fine");
  EXPECT_EQ(got.back().message(), "shutting down");
}

TEST(Serve, RethrowsWhatTheWorkThrewAfterStoppingTheCallbacks) {
  Participant service(options("controller", 5));
  StatusWriter status(service, 5, "controller");
  Pump pump([] { throw std::runtime_error("odometry from the future"); });
  ShutdownSignal shutdown;
  bool stopped = false;
  try {
    serve(
        pump, shutdown, status, [] { return ServiceState{}; }, [&] { stopped = true; });
    FAIL() << "serve returned although the work threw";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "odometry from the future");
  }
  EXPECT_TRUE(stopped);
  EXPECT_FALSE(shutdown.requested());
}

}  // namespace
}  // namespace visform::dds
