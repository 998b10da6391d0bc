// The world's tick protocol (WorldCore) on its own: no DDS, no processes,
// wall times made up by the test.
#include <gtest/gtest.h>

#include <chrono>
#include <stdexcept>
#include <string>
#include <vector>

#include "visform/core/error.hpp"
#include "visform/world/world_core.hpp"

using namespace visform;
using namespace visform::world;
using std::chrono::milliseconds;

namespace {

constexpr std::int64_t kMs = 1'000'000;  // ns
const WorldCore::WallTime kT0 = WorldCore::WallTime{} + std::chrono::hours(1);

// Robot 1 leads (no camera), 2 and 3 follow with cameras; 10 ms ticks, a
// frame every 3 ticks, 640 x 480 images.
WorldSetup threeRobots() {
  WorldSetup s;
  s.robots = {{1, {0, 0, 0}, 0.0, {}, 0.0},
              {2, {-1, 0.5, 0}, 0.0, {}, 0.1},
              {3, {-1, -0.5, 0}, 0.0, {}, 0.1}};
  return s;
}

ProtocolConfig lockstep() {
  ProtocolConfig c;
  c.lockstep = true;
  c.command_timeout_s = 2.0;
  return c;
}

// lockstep() with a 5 s grace for a robot's process that starts again.
ProtocolConfig lockstepWithRejoinGrace() {
  ProtocolConfig c = lockstep();
  c.rejoin_grace_s = 5.0;
  return c;
}

ProtocolConfig realtime() {
  ProtocolConfig c = lockstep();
  c.lockstep = false;
  return c;
}

// A WorldCore (neither copied nor moved: it owns the physics) started at kT0.
struct Started {
  explicit Started(const ProtocolConfig& c) : core(threeRobots(), c, {2, 3}) { core.start(kT0); }
  WorldCore core;
};

const CameraShot& shotOf(const std::vector<CameraShot>& shots, int id) {
  for (const auto& s : shots)
    if (s.id == id) return s;
  throw std::runtime_error("no shot of robot " + std::to_string(id));
}

// The first frame goes out and robot `id` never answers its tick: what the
// world makes of it 2 s later.
WorldCore::Poll silentFromTheFirstFrame(WorldCore& core, int id) {
  core.framesSent(0, core.cameraTick(0));
  core.expect(id, 0, kT0, false);
  return core.poll(id, kT0 + std::chrono::seconds(2));
}

// Every robot answers tick stamp_ns with a zero command (no pan command due).
void answerAll(WorldCore& core, std::int64_t stamp_ns) {
  for (int id : core.world().ids()) {
    core.expect(id, stamp_ns, kT0, false);
    core.onCommand(id, {stamp_ns, 0.0, 0.0}, kT0);
  }
}

// Tick stamp_ns is a camera tick: its frames go out, and camera robot id's
// controller answers the tick at once (its vision's pan command is still due).
void frameTickAnsweredByController(WorldCore& core, int id, std::int64_t stamp_ns) {
  core.framesSent(stamp_ns, core.cameraTick(stamp_ns));
  core.expect(id, stamp_ns, kT0, false);
  core.onCommand(id, {stamp_ns, 0.0, 0.0}, kT0);
}

std::vector<Event> eventsOf(WorldCore& core, const std::string& kind) {
  std::vector<Event> out;
  for (auto& e : core.world().takeEvents())
    if (e.kind == kind) out.push_back(e);
  return out;
}

}  // namespace

TEST(WorldCore, ARobotThatMissesItsCommandForTheTimeoutIsDeclaredDead) {
  Started started(lockstep());
  WorldCore& core = started.core;
  core.expect(1, 0, kT0, false);
  EXPECT_TRUE(core.waiting(1));
  EXPECT_NE(core.poll(1, kT0 + milliseconds(1999)), WorldCore::Poll::Dead);
  EXPECT_TRUE(core.world().alive(1));
  EXPECT_EQ(core.poll(1, kT0 + milliseconds(2000)), WorldCore::Poll::Dead);
  EXPECT_FALSE(core.world().alive(1));
  EXPECT_FALSE(core.waiting(1));
  const auto dead = eventsOf(core, "dead");
  ASSERT_EQ(dead.size(), 1U);
  EXPECT_EQ(dead[0].robots, std::vector<int>{1});
  EXPECT_EQ(dead[0].detail, "no cmd_vel for t=0.000 s within 2.0 s");
}

TEST(WorldCore, OnlyTheCommandStampedWithTheExpectedTickAnswersIt) {
  Started started(lockstep());
  WorldCore& core = started.core;
  core.expect(1, 20 * kMs, kT0, false);
  EXPECT_FALSE(core.onCommand(1, {10 * kMs, 1.0, 0.0}, kT0));  // a tick too old
  EXPECT_FALSE(core.answered(1));
  EXPECT_TRUE(core.onCommand(1, {20 * kMs, 1.0, 0.0}, kT0));
  EXPECT_TRUE(core.answered(1));
  EXPECT_EQ(core.poll(1, kT0 + std::chrono::seconds(5)), WorldCore::Poll::Wait);  // answered: never dead
  core.world().advance();
  EXPECT_GT(core.world().truth(1).v, 0.0) << "the command was applied";
}

TEST(WorldCore, OdometryIsSentAgainWhileTheCommandIsMissing) {
  Started started(lockstep());
  WorldCore& core = started.core;
  core.expect(1, 0, kT0, false);
  EXPECT_EQ(core.poll(1, kT0 + milliseconds(49)), WorldCore::Poll::Wait);
  EXPECT_EQ(core.poll(1, kT0 + milliseconds(50)), WorldCore::Poll::ResendOdometry);
  EXPECT_EQ(core.poll(1, kT0 + milliseconds(60)), WorldCore::Poll::Wait);
  EXPECT_EQ(core.poll(1, kT0 + milliseconds(110)), WorldCore::Poll::ResendOdometry);
  EXPECT_EQ(core.counts().odom_resends, 2);
  core.onCommand(1, {0, 0.0, 0.0}, kT0 + milliseconds(120));
  EXPECT_EQ(core.poll(1, kT0 + milliseconds(200)), WorldCore::Poll::Wait);
  EXPECT_EQ(core.counts().odom_resends, 2);
}

TEST(WorldCore, OnACameraTickTheFramesPanCommandIsWaitedFor) {
  Started started(lockstep());
  WorldCore& core = started.core;
  const auto shots = core.cameraTick(0);
  ASSERT_EQ(shots.size(), 2U);  // the leader has no camera
  EXPECT_TRUE(shotOf(shots, 2).draw && shotOf(shots, 3).draw);
  core.framesSent(0, shots);
  core.expect(2, 0, kT0, false);
  core.onCommand(2, {0, 0.0, 0.0}, kT0);
  EXPECT_TRUE(core.hasCommand(2));
  EXPECT_FALSE(core.answered(2)) << "the pan command of frame 0 is due too";
  core.onPanCommand(2, {0, 0.3, {}});
  EXPECT_TRUE(core.answered(2));
  EXPECT_DOUBLE_EQ(core.world().truth(2).pan_command, 0.3);
  // Robot 3 answers only its cmd_vel: declared dead for the missing pan command.
  core.expect(3, 0, kT0, false);
  core.onCommand(3, {0, 0.0, 0.0}, kT0);
  EXPECT_EQ(core.poll(3, kT0 + milliseconds(2000)), WorldCore::Poll::Dead);
  const auto dead = eventsOf(core, "dead");
  ASSERT_EQ(dead.size(), 1U);
  EXPECT_EQ(dead[0].detail, "no pan command for the frame of t=0.000 s within 2.0 s");
}

TEST(WorldCore, WithLatencyAFramesPanCommandIsAppliedLatencyLater) {
  ProtocolConfig c = lockstep();
  c.latency_ns = 30 * kMs;
  Started started(c);
  WorldCore& core = started.core;
  frameTickAnsweredByController(core, 2, 0);
  EXPECT_TRUE(core.answered(2)) << "frame 0's command is due only at t = 30 ms";
  core.world().advance();
  // Its answer comes early; it is kept, not applied.
  core.expect(2, 10 * kMs, kT0, false);
  core.onPanCommand(2, {0, 0.5, {}});
  core.onCommand(2, {10 * kMs, 0.0, 0.0}, kT0);
  EXPECT_TRUE(core.answered(2));
  EXPECT_DOUBLE_EQ(core.world().truth(2).pan_command, 0.0);
  core.world().advance();
  core.expect(2, 20 * kMs, kT0, false);
  core.onCommand(2, {20 * kMs, 0.0, 0.0}, kT0);
  EXPECT_DOUBLE_EQ(core.world().truth(2).pan_command, 0.0);
  core.world().advance();
  // t = 30 ms: a new frame goes out while frame 0's command falls due.
  core.framesSent(30 * kMs, core.cameraTick(30 * kMs));
  core.expect(2, 30 * kMs, kT0, false);
  EXPECT_DOUBLE_EQ(core.world().truth(2).pan_command, 0.5);
  core.onCommand(2, {30 * kMs, 0.0, 0.0}, kT0);
  EXPECT_TRUE(core.answered(2));
  // Frame 30's answer is due at 60 ms, not before.
  core.expect(2, 40 * kMs, kT0, false);
  core.onPanCommand(2, {30 * kMs, -0.5, {}});
  core.onCommand(2, {40 * kMs, 0.0, 0.0}, kT0);
  EXPECT_DOUBLE_EQ(core.world().truth(2).pan_command, 0.5);
}

TEST(WorldCore, TheWindowAskedForIsClippedAndUsedForTheNextFrameOnly) {
  Started started(lockstep());
  WorldCore& core = started.core;
  auto shots = core.cameraTick(0);
  EXPECT_TRUE(shotOf(shots, 2).window.whole());
  core.framesSent(0, shots);
  for (int id : {1, 2, 3}) {
    core.expect(id, 0, kT0, false);
    core.onCommand(id, {0, 0.0, 0.0}, kT0);
  }
  // Robot 2 asks for a window that runs off the image's corner.
  core.onPanCommand(2, {0, 0.0, {600, 400, 100, 200}});
  core.onPanCommand(3, {0, 0.0, {}});
  ASSERT_TRUE(core.answered(2) && core.answered(3));
  shots = core.cameraTick(30 * kMs);
  EXPECT_EQ(shotOf(shots, 2).window, (Window{600, 400, 40, 80}));
  EXPECT_TRUE(shotOf(shots, 3).window.whole());
  core.framesSent(30 * kMs, shots);
  EXPECT_EQ(core.counts().frames_whole, 3);
  EXPECT_EQ(core.counts().frames_windowed, 1);
  // Its answer to that frame asks for the whole image: the next one is whole.
  core.expect(2, 30 * kMs, kT0, false);
  core.onCommand(2, {30 * kMs, 0.0, 0.0}, kT0);
  core.onPanCommand(2, {30 * kMs, 0.0, {}});
  EXPECT_TRUE(shotOf(core.cameraTick(60 * kMs), 2).window.whole());
}

TEST(WorldCore, AWindowThatMissesOrCoversTheImageIsTheWholeImage) {
  EXPECT_TRUE(clipWindow({700, 10, 50, 50}, 640, 480).whole());
  EXPECT_TRUE(clipWindow({0, 0, 640, 480}, 640, 480).whole());
  EXPECT_TRUE(clipWindow({0, 0, 5000, 5000}, 640, 480).whole());
  EXPECT_TRUE(clipWindow({10, 10, 0, 50}, 640, 480).whole());
  EXPECT_EQ(clipWindow({10, 20, 30, 40}, 640, 480), (Window{10, 20, 30, 40}));
  // An offset near the 32-bit limit does not wrap around.
  EXPECT_TRUE(clipWindow({4'294'967'000U, 0, 1000, 10}, 640, 480).whole());
}

TEST(WorldCore, ADeadRobotsFramesAreWholeAndSentOnlyAsProbes) {
  Started started(lockstep());
  WorldCore& core = started.core;
  auto shots = core.cameraTick(0);
  core.framesSent(0, shots);
  core.expect(2, 0, kT0, false);
  core.onCommand(2, {0, 0.0, 0.0}, kT0);
  core.onPanCommand(2, {0, 0.0, {100, 100, 200, 100}});
  core.framesSent(30 * kMs, core.cameraTick(30 * kMs));  // drawn in the window
  EXPECT_EQ(core.counts().frames_windowed, 1);
  // Frame 30 is never answered: robot 2 is declared dead.
  core.expect(2, 30 * kMs, kT0, false);
  core.onCommand(2, {30 * kMs, 0.0, 0.0}, kT0);
  ASSERT_EQ(core.poll(2, kT0 + std::chrono::seconds(2)), WorldCore::Poll::Dead);
  shots = core.cameraTick(60 * kMs);
  EXPECT_TRUE(shotOf(shots, 2).window.whole());
  EXPECT_FALSE(shotOf(shots, 2).draw) << "its last frame is unanswered: no new one yet";
  EXPECT_TRUE(shotOf(shots, 3).draw);
  // One probe time after the last frame, a whole one goes out.
  EXPECT_FALSE(shotOf(core.cameraTick(1020 * kMs), 2).draw);
  shots = core.cameraTick(1030 * kMs);
  EXPECT_TRUE(shotOf(shots, 2).draw);
  EXPECT_TRUE(shotOf(shots, 2).window.whole());
}

TEST(WorldCore, ALiveLockstepCameraDrawsEveryFrame) {
  ProtocolConfig c = lockstep();
  c.latency_ns = 30 * kMs;  // frame 0 is still unanswered when frame 30 is due
  Started started(c);
  WorldCore& core = started.core;
  core.framesSent(0, core.cameraTick(0));
  const auto shots = core.cameraTick(30 * kMs);
  EXPECT_TRUE(shotOf(shots, 2).draw && shotOf(shots, 3).draw);
}

TEST(WorldCore, InRealtimeAFrameIsDueWhenTheLastIsAnsweredOrAfterTheProbeTime) {
  Started started(realtime());
  WorldCore& core = started.core;
  core.framesSent(0, core.cameraTick(0));
  core.onPanCommand(2, {0, 0.2, {10, 10, 100, 100}});
  EXPECT_DOUBLE_EQ(core.world().truth(2).pan_command, 0.2) << "realtime applies it at once";
  auto shots = core.cameraTick(30 * kMs);
  EXPECT_TRUE(shotOf(shots, 2).draw);
  EXPECT_EQ(shotOf(shots, 2).window, (Window{10, 10, 100, 100}));
  EXPECT_FALSE(shotOf(shots, 3).draw) << "robot 3's vision has not answered frame 0";
  core.framesSent(30 * kMs, shots);
  // Frame 30 goes unanswered (lost on the way): robot 2's vision answered
  // frame 0, so its next frame goes two camera periods later, in its window.
  shots = core.cameraTick(60 * kMs);
  EXPECT_FALSE(shotOf(shots, 2).draw);
  shots = core.cameraTick(90 * kMs);
  EXPECT_TRUE(shotOf(shots, 2).draw) << "a lost frame is followed by the next";
  EXPECT_EQ(shotOf(shots, 2).window, (Window{10, 10, 100, 100}));
  EXPECT_FALSE(shotOf(shots, 3).draw) << "robot 3's vision never answered: probes only";
  core.framesSent(90 * kMs, shots);
  // No answer for longer than answer_grace (0.5 s): only probes, whole.
  shots = core.cameraTick(600 * kMs);
  EXPECT_FALSE(shotOf(shots, 2).draw);
  EXPECT_TRUE(shotOf(shots, 2).window.whole());
  EXPECT_TRUE(shotOf(core.cameraTick(1000 * kMs), 3).draw);
  EXPECT_FALSE(shotOf(core.cameraTick(1080 * kMs), 2).draw);
  EXPECT_TRUE(shotOf(core.cameraTick(1090 * kMs), 2).draw);
}

TEST(WorldCore, InRealtimeARobotWithoutFreshCommandsStopsBeforeItIsDeclaredDead) {
  Started started(realtime());
  WorldCore& core = started.core;
  World& world = core.world();
  ASSERT_TRUE(core.onCommand(2, {0, 0.8, 0.0}, kT0));
  for (int i = 0; i < 20; ++i) world.advance();
  core.poll(2, kT0 + milliseconds(499));
  for (int i = 0; i < 20; ++i) world.advance();
  EXPECT_NEAR(world.truth(2).v, 0.8, 0.05) << "its command is held for command_hold (0.5 s)";
  EXPECT_EQ(core.poll(2, kT0 + milliseconds(501)), WorldCore::Poll::Wait);
  for (int i = 0; i < 50; ++i) world.advance();
  EXPECT_NEAR(world.truth(2).v, 0.0, 0.05) << "then it stops";
  EXPECT_TRUE(world.alive(2)) << "and is declared dead only after command_timeout";
  ASSERT_TRUE(core.onCommand(2, {1000 * kMs, 0.5, 0.0}, kT0 + milliseconds(1000)));
  core.poll(2, kT0 + milliseconds(1010));
  for (int i = 0; i < 50; ++i) world.advance();
  EXPECT_NEAR(world.truth(2).v, 0.5, 0.05) << "a fresh command moves it again";
}

TEST(WorldCore, ARevivedRobotIsAcceptedAgain) {
  Started started(lockstep());
  WorldCore& core = started.core;
  core.expect(1, 0, kT0, false);
  ASSERT_EQ(core.poll(1, kT0 + std::chrono::seconds(2)), WorldCore::Poll::Dead);
  core.world().takeEvents();
  // Dead: not waited for, and a command too old does not revive it.
  core.expect(1, 200 * kMs, kT0, false);
  EXPECT_FALSE(core.waiting(1));
  EXPECT_FALSE(core.onCommand(1, {50 * kMs, 0.0, 0.0}, kT0));
  EXPECT_FALSE(core.world().alive(1));
  // Its controller is back and answers a recent tick.
  EXPECT_TRUE(core.onCommand(1, {190 * kMs, 1.0, 0.0}, kT0));
  EXPECT_TRUE(core.world().alive(1));
  const auto revived = eventsOf(core, "revived");
  ASSERT_EQ(revived.size(), 1U);
  EXPECT_EQ(revived[0].detail, "cmd_vel for t=0.190 s");
  core.world().advance();
  EXPECT_GT(core.world().truth(1).v, 0.0) << "the reviving command is applied";
  // The next tick waits for it again, and its answer counts.
  core.expect(1, 210 * kMs, kT0, false);
  EXPECT_TRUE(core.waiting(1));
  EXPECT_TRUE(core.onCommand(1, {210 * kMs, 0.0, 0.0}, kT0));
  EXPECT_TRUE(core.answered(1));
}

TEST(WorldCore, ACameraRobotIsRevivedOnlyOnceItsVisionAnswersToo) {
  Started started(lockstep());
  WorldCore& core = started.core;
  ASSERT_EQ(silentFromTheFirstFrame(core, 2), WorldCore::Poll::Dead);
  core.expect(2, 300 * kMs, kT0, false);
  EXPECT_FALSE(core.onCommand(2, {300 * kMs, 0.0, 0.0}, kT0)) << "its vision is still silent";
  EXPECT_FALSE(core.world().alive(2));
  core.onPanCommand(2, {270 * kMs, 0.0, {50, 50, 50, 50}});
  EXPECT_TRUE(core.onCommand(2, {300 * kMs, 0.0, 0.0}, kT0));
  EXPECT_TRUE(core.world().alive(2));
  const auto revived = eventsOf(core, "revived");
  ASSERT_EQ(revived.size(), 1U);
  EXPECT_EQ(revived[0].detail, "cmd_vel for t=0.300 s and its vision answers again");
  // It starts afresh: no pan command of the frame before its death is due,
  // and its next frame is whole (the window asked for while dead is not used).
  core.expect(2, 310 * kMs, kT0, false);
  core.onCommand(2, {310 * kMs, 0.0, 0.0}, kT0);
  EXPECT_TRUE(core.answered(2));
  const auto shots = core.cameraTick(330 * kMs);
  EXPECT_TRUE(shotOf(shots, 2).draw);
  EXPECT_TRUE(shotOf(shots, 2).window.whole());
}

TEST(WorldCore, InRealtimeASilentRobotIsDeadAfterTheTimeoutAndAnyCommandRevivesIt) {
  Started started(realtime());
  WorldCore& core = started.core;
  EXPECT_TRUE(core.onCommand(1, {0, 0.0, 0.0}, kT0 + milliseconds(1000)));
  EXPECT_EQ(core.poll(1, kT0 + milliseconds(3000)), WorldCore::Poll::Wait);
  EXPECT_EQ(core.poll(1, kT0 + milliseconds(3001)), WorldCore::Poll::Dead);
  EXPECT_FALSE(core.world().alive(1));
  auto dead = eventsOf(core, "dead");
  ASSERT_EQ(dead.size(), 1U);
  EXPECT_EQ(dead[0].detail, "no cmd_vel for 2.0 s (realtime)");
  EXPECT_TRUE(core.onCommand(1, {5000 * kMs, 0.0, 0.0}, kT0 + milliseconds(5000)));
  EXPECT_TRUE(core.world().alive(1));
  EXPECT_EQ(core.poll(1, kT0 + milliseconds(6000)), WorldCore::Poll::Wait);
}

TEST(WorldCore, TheFirstTicksGraceIsCountedOnceForAllRobots) {
  ProtocolConfig c = lockstep();
  c.first_tick_grace_s = 10.0;
  Started started(c);
  WorldCore& core = started.core;
  core.expect(1, 0, kT0, true);
  EXPECT_EQ(core.deadline(1), kT0 + std::chrono::seconds(12));
  ASSERT_EQ(core.poll(1, kT0 + std::chrono::seconds(12)), WorldCore::Poll::Dead);
  // Robot 2's wait starts when robot 1's ended: no second grace, but a whole
  // command timeout of its own.
  core.expect(2, 0, kT0 + std::chrono::seconds(12), true);
  EXPECT_EQ(core.deadline(2), kT0 + std::chrono::seconds(14));
  // A robot waited for early in the first tick gets the shared deadline.
  core.expect(3, 0, kT0 + std::chrono::seconds(1), true);
  EXPECT_EQ(core.deadline(3), kT0 + std::chrono::seconds(12));
  // Later ticks have no grace.
  core.expect(3, 10 * kMs, kT0 + std::chrono::seconds(20), false);
  EXPECT_EQ(core.deadline(3), kT0 + std::chrono::seconds(22));
}

TEST(WorldCore, AnswersOfFramesInFlightAreAppliedInFrameOrder) {
  ProtocolConfig c = lockstep();
  c.latency_ns = 30 * kMs;
  Started started(c);
  WorldCore& core = started.core;
  core.framesSent(0, core.cameraTick(0));
  answerAll(core, 0);
  core.framesSent(30 * kMs, core.cameraTick(30 * kMs));
  // Frame 30's answer comes before frame 0's.
  core.onPanCommand(2, {30 * kMs, 0.7, {}});
  core.onPanCommand(2, {0, 0.4, {}});
  core.expect(2, 30 * kMs, kT0, false);
  core.onCommand(2, {30 * kMs, 0.0, 0.0}, kT0);
  EXPECT_TRUE(core.answered(2));
  EXPECT_DOUBLE_EQ(core.world().truth(2).pan_command, 0.4);
  core.expect(2, 60 * kMs, kT0, false);
  core.onCommand(2, {60 * kMs, 0.0, 0.0}, kT0);
  EXPECT_TRUE(core.answered(2));
  EXPECT_DOUBLE_EQ(core.world().truth(2).pan_command, 0.7);
}

TEST(WorldCore, RejectsACameraOfARobotItDoesNotHave) {
  EXPECT_THROW(WorldCore(threeRobots(), lockstep(), {2, 9}), core::InputError);
}

TEST(WorldCore, ARejoiningRobotIsAliveAtOnceAndItsFirstAnswerGetsTheGrace) {
  Started s(lockstepWithRejoinGrace());
  WorldCore& core = s.core;
  core.expect(1, 0, kT0, false);
  EXPECT_EQ(core.poll(1, kT0 + milliseconds(2001)), WorldCore::Poll::Dead);
  ASSERT_FALSE(core.world().alive(1));
  core.rejoin(1, "controller", "robot1/controller started again and matched");
  EXPECT_EQ(core.rejoining(1), std::vector<std::string>{"controller"});
  EXPECT_TRUE(core.world().alive(1));
  core.expect(1, 10 * kMs, kT0, false);
  EXPECT_TRUE(core.waiting(1));
  EXPECT_NE(core.poll(1, kT0 + milliseconds(6000)), WorldCore::Poll::Dead);  // 2 s + 5 s grace
  EXPECT_TRUE(core.onCommand(1, {10 * kMs, 0.1, 0.0}, kT0 + milliseconds(6000)));
  EXPECT_TRUE(core.answered(1));
  core.expect(1, 20 * kMs, kT0 + milliseconds(6000), false);  // once answered: no more grace
  EXPECT_TRUE(core.rejoining(1).empty());
  EXPECT_EQ(core.poll(1, kT0 + milliseconds(8001)), WorldCore::Poll::Dead);
}

TEST(WorldCore, ARestartedVisionKeepsTheGraceUntilItAnsweredAFrame) {
  // Its robot's controller answers the ticks between frames at once: that
  // says nothing of the new vision process, whose first frame may come
  // ticks later and take long (discovery, its first whole frame).
  Started s(lockstepWithRejoinGrace());
  WorldCore& core = s.core;
  frameTickAnsweredByController(core, 2, 0);
  ASSERT_EQ(core.poll(2, kT0 + milliseconds(2001)), WorldCore::Poll::Dead);  // no pan command
  core.rejoin(2, "vision", "robot2/vision started again and matched");
  for (std::int64_t t : {10 * kMs, 20 * kMs}) {  // not camera ticks: the controller answers
    core.expect(2, t, kT0, false);
    EXPECT_TRUE(core.onCommand(2, {t, 0.0, 0.0}, kT0));
    EXPECT_TRUE(core.answered(2));
  }
  frameTickAnsweredByController(core, 2, 30 * kMs);
  EXPECT_EQ(core.rejoining(2), std::vector<std::string>{"vision"});
  EXPECT_NE(core.poll(2, kT0 + milliseconds(6900)), WorldCore::Poll::Dead);  // 2 s + 5 s
  core.onPanCommand(2, {30 * kMs, 0.1, {}});
  EXPECT_TRUE(core.answered(2));
  core.expect(2, 40 * kMs, kT0 + milliseconds(6900), false);
  EXPECT_TRUE(core.rejoining(2).empty());
  EXPECT_EQ(core.poll(2, kT0 + milliseconds(8901)), WorldCore::Poll::Dead);  // no grace now
}

TEST(WorldCore, ARestartThatNeverAnswersIsDeclaredDeadAfterItsGraceAndSaysSo) {
  Started s(lockstepWithRejoinGrace());
  WorldCore& core = s.core;
  frameTickAnsweredByController(core, 3, 0);
  ASSERT_EQ(core.poll(3, kT0 + milliseconds(2001)), WorldCore::Poll::Dead);
  core.world().takeEvents();
  core.rejoin(3, "vision", "robot3/vision started again and matched");
  frameTickAnsweredByController(core, 3, 30 * kMs);
  EXPECT_EQ(core.poll(3, kT0 + milliseconds(7001)), WorldCore::Poll::Dead);
  const auto dead = eventsOf(core, "dead");
  ASSERT_EQ(dead.size(), 1u);
  EXPECT_NE(dead[0].detail.find("the restarted vision never answered"), std::string::npos) << dead[0].detail;
  EXPECT_TRUE(core.rejoining(3).empty());
  EXPECT_THROW(core.rejoin(3, "camera", "?"), core::InputError);
}

TEST(WorldCore, InLockstepADeadRobotGetsFramesAndOdometryOnlyAsProbes) {
  Started s(lockstep());
  WorldCore& core = s.core;
  core.framesSent(0, core.cameraTick(0));
  core.expect(1, 0, kT0, false);
  core.expect(2, 0, kT0, false);
  ASSERT_EQ(core.poll(1, kT0 + std::chrono::seconds(2)), WorldCore::Poll::Dead);
  ASSERT_EQ(core.poll(2, kT0 + std::chrono::seconds(2)), WorldCore::Poll::Dead);
  // Robot 1 (no camera): every probe_ns from its death on.
  EXPECT_TRUE(core.odometryDue(1, 10 * kMs));  // the first after its death
  EXPECT_FALSE(core.odometryDue(1, 20 * kMs));
  EXPECT_TRUE(core.odometryDue(1, 1010 * kMs));
  EXPECT_TRUE(core.odometryDue(3, 20 * kMs));  // a live robot: every tick
  // Robot 2 (a camera): on the ticks of its probe frames only.
  EXPECT_FALSE(core.odometryDue(2, 10 * kMs));
  // Its vision answering at once does not bring the next frame sooner.
  core.onPanCommand(2, {0, 0.0, {}});
  EXPECT_FALSE(shotOf(core.cameraTick(30 * kMs), 2).draw);
  EXPECT_FALSE(core.odometryDue(2, 30 * kMs));
  EXPECT_FALSE(core.odometryDue(2, 1010 * kMs));
  EXPECT_TRUE(shotOf(core.cameraTick(1020 * kMs), 2).draw);
  EXPECT_TRUE(core.odometryDue(2, 1020 * kMs));
}

TEST(WorldCore, ADeadCameraRobotWhoseServicesAnswerItsProbeTickIsRevived) {
  // Declared dead for a stall (both services alive, late): its controller
  // answers the probe frame's tick after that frame's observations, its
  // vision that frame's pan command: alive again, however late they come.
  Started s(lockstep());
  WorldCore& core = s.core;
  ASSERT_EQ(silentFromTheFirstFrame(core, 2), WorldCore::Poll::Dead);
  core.world().takeEvents();
  std::int64_t probe = -1;
  for (std::int64_t t = 10 * kMs; t <= 1100 * kMs && probe < 0; t += 10 * kMs) {
    const bool camera_tick = (t / kMs) % 30 == 0;
    const auto shots = camera_tick ? core.cameraTick(t) : std::vector<CameraShot>{};
    if (camera_tick) core.framesSent(t, shots);
    core.expect(2, t, kT0, false);
    if (core.odometryDue(2, t)) {
      ASSERT_TRUE(camera_tick && shotOf(shots, 2).draw) << "odometry without a frame at t=" << t;
      probe = t;
    }
  }
  ASSERT_EQ(probe, 1020 * kMs);
  // The answers come late (the world went on 50 ticks): the newest probe's still count.
  core.expect(2, probe + 500 * kMs, kT0, false);
  core.onPanCommand(2, {probe, 0.0, {}});
  EXPECT_FALSE(core.onCommand(2, {probe - 30 * kMs, 0.0, 0.0}, kT0)) << "not a probe, not recent";
  EXPECT_TRUE(core.onCommand(2, {probe, 0.0, 0.0}, kT0));
  EXPECT_TRUE(core.world().alive(2));
  EXPECT_EQ(eventsOf(core, "revived").size(), 1U);
}
