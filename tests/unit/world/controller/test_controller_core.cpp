#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "controller_core.hpp"
#include "visform/core/angles.hpp"
#include "visform/world/oracle.hpp"
#include "visform/world/world.hpp"

using namespace visform;

namespace {

// Leader on a gentle circle, follower 2 behind-right (lf, alpha of eq 5.2 is
// the bearing follower -> leader minus the leader heading), follower 3 on both (2lf).
const char* kThree = R"(name: three
seed: 3
time: {dt: 0.01, duration: 3, measurement_period: 0.03}
robots:
  - id: 1
    pose: [0, 0, 0]
    speed: 0.3
    trajectory: {type: circle, v: 0.3, w: 0.1}
  - id: 2
    pose: [-1.2, -0.9, 0]
    follow: {leader: 1, ell: 1.2, alpha_deg: 45}
  - id: 3
    pose: [-1.3, 0.9, 0]
    follow: {leaders: [1, 2], ell: [1.2, 1.4]}
)";

world::WorldSetup setupOf(const scenario::Scenario& sc) {
  world::WorldSetup s;
  s.control_dt = sc.time.dt;
  s.seed = sc.seed;
  for (const auto& r : sc.robots) {
    world::RobotSetup rs;
    rs.id = r.id;
    rs.pose = r.pose;
    rs.v0 = r.speed;
    rs.body.limits = r.limits;
    rs.camera_d = r.limits.d;
    s.robots.push_back(rs);
  }
  return s;
}

using Frame = std::optional<std::vector<controller_service::Seen>>;

// What robot `id` sees at tick n of a loop closed through the pure world: an
// oracle frame every 3rd tick, as the lockstep world sends them, of every other
// robot in `truth` that `hidden(other)` leaves in view; nothing in between.
Frame oracleFrame(int n, const std::vector<world::RobotTruth>& truth, int id, const world::World& w,
                  const std::function<bool(int)>& hidden = {}) {
  if (n % 3 != 0) return std::nullopt;
  Frame frame{std::in_place};
  for (const auto& other : truth) {
    if (other.id == id || (hidden && hidden(other.id))) continue;
    const auto o = world::oracleObservation(other.id, other.pose, w.truth(id).pose, 0.0, 0.0);
    frame->push_back({other.id, o.ell, o.alpha, o.theta});
  }
  return frame;
}

// kThree's followers' spec errors |e| now: 2 at (1.2, 45 deg) from 1 (lf),
// 3 at 1.2 from 1 and 1.4 from 2 (2lf).
std::map<int, double> threeErrors(const world::World& w) {
  std::map<int, double> err;
  const auto& p1 = w.truth(1).pose;
  const auto& p2 = w.truth(2).pose;
  const auto& p3 = w.truth(3).pose;
  const auto o21 = world::oracleObservation(1, p1, p2, 0.0, 0.0);
  err[2] = std::hypot(o21.ell - 1.2, core::angleDiff(o21.alpha, core::deg2rad(45)));
  const auto o31 = world::oracleObservation(1, p1, p3, 0.0, 0.0);
  const auto o32 = world::oracleObservation(2, p2, p3, 0.0, 0.0);
  err[3] = std::hypot(o31.ell - 1.2, o32.ell - 1.4);
  return err;
}

// Closes each robot's controller core through the pure world with oracle
// observations every 3rd tick, as the lockstep world does; `hide(t, observer,
// seen)` can blind a camera. Returns the final spec errors |e| per follower.
template <class Hide>
std::map<int, double> closeLoop(const scenario::Scenario& sc, double seconds, Hide hide,
                                std::map<int, controller_service::Mode>* modes = nullptr,
                                std::function<bool(double, int)> dead = {}) {
  world::World w(setupOf(sc));
  std::map<int, controller_service::ControllerCore> cores;
  for (const auto& r : sc.robots) cores.emplace(r.id, controller_service::ControllerCore(sc, r.id));
  const int ticks = static_cast<int>(std::lround(seconds / sc.time.dt));
  for (int n = 0; n < ticks; ++n) {
    const double t = n * sc.time.dt;
    const auto truth = w.truth();
    for (auto& [id, core] : cores) {
      const Frame frame = oracleFrame(n, truth, id, w, [&](int seen) { return hide(t, id, seen); });
      const auto odo = w.odometry(id);
      const control::Command c = core.step(t, odo.v, odo.w, frame);
      EXPECT_TRUE(std::isfinite(c.v) && std::isfinite(c.w)) << "robot" << id << " t=" << t;
      EXPECT_LE(std::abs(c.v), sc.robot(id).limits.vmax + 1e-12);
      EXPECT_LE(std::abs(c.w), sc.robot(id).limits.wmax + 1e-12);
      if (dead && dead(t, id))
        w.setCommand(id, 0.0, 0.0);  // its controller is gone: the robot brakes, still in view
      else
        w.setCommand(id, c.v, c.w);
      if (modes) (*modes)[id] = core.mode();
    }
    w.advance();
  }
  return threeErrors(w);
}

}  // namespace

TEST(ControllerCore, LeaderTracksItsTrajectory) {
  const auto sc = scenario::parseScenario(kThree);
  controller_service::ControllerCore leader(sc, 1);
  EXPECT_TRUE(leader.isLeader());
  EXPECT_EQ(leader.mode(), controller_service::Mode::Leader);
  control::Command c;
  for (int n = 0; n < 100; ++n) c = leader.step(n * 0.01, 0.3, 0.1, std::nullopt);
  EXPECT_NEAR(c.v, 0.3, 1e-6);
  EXPECT_NEAR(c.w, 0.1, 1e-6);
  // Dead reckoning integrated the odometry: 1 s on the arc of radius 3.
  EXPECT_NEAR(leader.deadReckoned().theta, 0.1, 1e-9);
  EXPECT_NEAR(leader.deadReckoned().x, 3.0 * std::sin(0.1), 1e-9);
}

TEST(ControllerCore, FollowersConvergeThroughThePhysicsWithOracleFrames) {
  const auto sc = scenario::parseScenario(kThree);
  std::map<int, controller_service::Mode> modes;
  const auto err = closeLoop(
      sc, 8.0, [](double, int, int) { return false; }, &modes);
  EXPECT_LT(err.at(2), 0.05) << "lf follower";
  EXPECT_LT(err.at(3), 0.05) << "2lf follower";
  EXPECT_EQ(modes.at(2), controller_service::Mode::Lf);
  EXPECT_EQ(modes.at(3), controller_service::Mode::TwoLf);
}

TEST(ControllerCore, TwoLeaderFollowerFallsBackWhenOneLeaderIsLost) {
  const auto sc = scenario::parseScenario(kThree);
  std::map<int, controller_service::Mode> modes;
  // From t = 4 s robot 3 no longer sees robot 2.
  closeLoop(
      sc, 6.0,
      [](double t, int observer, int seen) { return t > 4.0 && observer == 3 && seen == 2; },
      &modes);
  EXPECT_EQ(modes.at(3), controller_service::Mode::LfFallback);
  EXPECT_EQ(modes.at(2), controller_service::Mode::Lf);
}

TEST(ControllerCore, TwoLeaderFollowerFallsBackWhenALeaderInViewStopsWhileTheOtherMovesOn) {
  // Robot 2 dies at 4 s (brakes and stands, still seen): robot 3 follows robot 1
  // alone; robot 2 moving again (alive from 7 s) makes it a leader again.
  const auto sc = scenario::parseScenario(kThree);
  std::map<int, controller_service::Mode> modes;
  const auto never = [](double, int, int) { return false; };
  closeLoop(sc, 6.0, never, &modes, [](double t, int id) { return id == 2 && t > 4.0; });
  EXPECT_EQ(modes.at(3), controller_service::Mode::LfFallback);
  closeLoop(sc, 9.5, never, &modes, [](double t, int id) { return id == 2 && t > 4.0 && t < 7.0; });
  EXPECT_EQ(modes.at(3), controller_service::Mode::TwoLf);
  // The whole formation standing still: nobody departed from anything.
  controller_service::ControllerCore core(sc, 3);
  for (int n = 0; n < 300; ++n)
    core.step(n * 0.01, 0.0, 0.0,
              n % 3 ? std::nullopt
                    : std::optional<std::vector<controller_service::Seen>>(
                          {{1, 1.2, 0.5, 0.0}, {2, 1.4, -0.5, 0.0}}));
  EXPECT_EQ(core.mode(), controller_service::Mode::TwoLf);
}

TEST(ControllerCore, TwoLeaderFollowerWaitsUntilItHasSeenBothLeaders) {
  const auto sc = scenario::parseScenario(kThree);
  std::map<int, controller_service::Mode> modes_early, modes;
  // Robot 3 sees robot 2 only from t = 2 s on: until then it looks (and slows
  // down) instead of following robot 1 alone; then it takes its 2lf place.
  auto hide = [](double t, int observer, int seen) {
    return t < 2.0 && observer == 3 && seen == 2;
  };
  closeLoop(sc, 1.5, hide, &modes_early);
  EXPECT_EQ(modes_early.at(3), controller_service::Mode::Acquiring);
  const auto err = closeLoop(sc, 10.0, hide, &modes);
  EXPECT_EQ(modes.at(3), controller_service::Mode::TwoLf);
  EXPECT_LT(err.at(3), 0.05);
}

TEST(ControllerCore, TwoLeaderFollowerWithBothLeadersInOneLineOfSightFollowsTheNearerOne) {
  // Robot 3 sees robots 1 and 2 at one bearing (beta = alpha + theta = 0, eq
  // 5.4: sin delta = 0, singular for the 2lf law), robot 2 nearer: it follows
  // robot 2 alone at its designed place (the 2lf law would only slow down,
  // and behind its leaders' line it would fall back along it for good); its
  // leaders seen apart again (sin delta 0.72 >= kSingularClear), 2lf again.
  const auto sc = scenario::parseScenario(kThree);
  controller_service::ControllerCore core(sc, 3);
  using Seen = std::vector<controller_service::Seen>;
  auto run = [&](int from, int to, const Seen& seen) {
    for (int n = from; n < to; ++n)
      core.step(n * 0.01, 0.0, 0.0, n % 3 ? std::nullopt : std::optional<Seen>(seen));
  };
  run(0, 100, {{1, 2.4, 0.1, -0.1}, {2, 1.2, 0.05, -0.05}});
  EXPECT_EQ(core.mode(), controller_service::Mode::LfFallback);
  ASSERT_TRUE(core.fallbackLeader().has_value());
  EXPECT_EQ(*core.fallbackLeader(), 2);
  // Apart, but not yet kSingularClear apart (sin 0.2): it keeps the fallback.
  run(100, 200, {{1, 2.4, 0.1, 0.0}, {2, 1.2, 0.0, -0.1}});
  EXPECT_EQ(core.mode(), controller_service::Mode::LfFallback);
  run(200, 300, {{1, 2.4, 0.2, 0.2}, {2, 1.2, -0.2, -0.2}});
  EXPECT_EQ(core.mode(), controller_service::Mode::TwoLf);
}

TEST(ControllerCore, FallbackTakesTheDesignedPlaceNotTheCurrentOne) {
  const auto sc = scenario::parseScenario(kThree);
  std::map<int, controller_service::Mode> modes;
  // Robot 3 never sees robot 2: after the acquisition timeout it follows
  // robot 1 alone, at its designed place (formation::designedShape). As robot
  // 2 holds its own place, robot 3's 2lf spec is then met as well; holding
  // its start offset (ell 1.58 to robot 1) would miss it by ~0.4 m.
  const auto err = closeLoop(
      sc, 16.0, [](double, int observer, int seen) { return observer == 3 && seen == 2; }, &modes);
  EXPECT_EQ(modes.at(3), controller_service::Mode::LfFallback);
  EXPECT_LT(err.at(3), 0.1);
}

TEST(ControllerCore, FollowerWithoutLeaderStopsSafely) {
  const auto sc = scenario::parseScenario(kThree);
  controller_service::ControllerCore f(sc, 2);
  control::Command c;
  double v = 0.3;
  for (int n = 0; n < 300; ++n) {
    std::optional<std::vector<controller_service::Seen>> frame;
    if (n % 3 == 0) frame.emplace();  // frames arrive, but they are empty
    c = f.step(n * 0.01, v, 0.0, frame);
    ASSERT_TRUE(std::isfinite(c.v) && std::isfinite(c.w));
    v = c.v;
  }
  EXPECT_EQ(f.mode(), controller_service::Mode::Stopped);
  EXPECT_EQ(f.statusText(), "leader lost");
  EXPECT_NEAR(c.v, 0.0, 0.05);
}

// The status topic and the logs keep the words they had as strings.
TEST(ControllerCore, ModesAndStatusesPrintAsTheirWords) {
  using controller_service::Mode;
  using controller_service::TickStatus;
  using controller_service::toString;
  const std::map<Mode, std::string> words{
      {Mode::Leader, "leader"},         {Mode::Lf, "lf"},
      {Mode::TwoLf, "2lf"},             {Mode::LfFallback, "lf-fallback"},
      {Mode::Acquiring, "acquiring"},   {Mode::Stopped, "stopped"},
      {Mode::Turning, "turning"}};
  for (const auto& [mode, word] : words) EXPECT_EQ(toString(mode), word);
  TickStatus s;
  EXPECT_EQ(toString(Mode::Lf, s), "ok");
  s.law = control::CommandStatus::LeaderLost;
  EXPECT_EQ(toString(Mode::Stopped, s), "leader lost");
  EXPECT_EQ(toString(Mode::Acquiring, s), "looking for both leaders");
  EXPECT_EQ(toString(Mode::Turning, s), "turning toward the leader lost behind");
  s.fallback_leader = 1;
  EXPECT_EQ(toString(Mode::LfFallback, s), "fallback to robot1: leader lost");
  s.law = control::CommandStatus::Ok;
  s.clamped = true;
  EXPECT_EQ(toString(Mode::LfFallback, s), "fallback to robot1 (clamped)");
  s.replaced = true;
  EXPECT_EQ(toString(Mode::LfFallback, s), "non-finite command replaced by a stop");
}

// Robot 2 sees its leader once at beta = alpha + theta (eq 5.4), then never
// again; the odometry reports what it commands (an ideal robot). Returns the
// commands of `seconds`; frames (empty ones) keep coming for `frames_for` s.
std::vector<control::Command> loseLeaderAt(controller_service::ControllerCore& f, double alpha,
                                           double theta, double seconds = 4.9,
                                           double frames_for = 1e9) {
  std::vector<control::Command> out;
  double v = 0.0, w = 0.0;
  for (int n = 0; n < std::lround(seconds / 0.01); ++n) {
    std::optional<std::vector<controller_service::Seen>> frame;
    if (n % 3 == 0 && n * 0.01 < frames_for) frame.emplace();
    if (n == 0) frame->push_back({1, 1.2, alpha, theta});
    const control::Command c = f.step(n * 0.01, v, w, frame);
    v = c.v;
    w = c.w;
    out.push_back(c);
  }
  return out;
}

TEST(ControllerCore, TurnsInPlaceTowardALeaderLostBehindItForOneFullTurn) {
  const auto sc = scenario::parseScenario(kThree);
  controller_service::ControllerCore f(sc, 2);
  // Seen behind on its left (beta = 2.9 rad), then lost: the law stops it.
  const auto c = loseLeaderAt(f, 2.5, 0.4);
  const double rate = controller_service::kTurnToLookRate;
  int first = -1, last = -1;
  for (int n = 0; n < static_cast<int>(c.size()); ++n)
    if (std::abs(c[n].w) == rate) {
      if (first < 0) first = n;
      last = n;
    }
  ASSERT_GE(first, 0) << "it never turned";
  EXPECT_GE(first, static_cast<int>(std::lround(controller_service::kTurnToLookAfter / 0.01)));
  EXPECT_LT(std::abs(c[first - 1].w), 0.05) << "stopped first";
  EXPECT_GT(c[first].w, 0.0) << "counter-clockwise, toward it";
  double turned = 0.0;
  for (int n = first; n <= last; ++n) {
    EXPECT_LT(std::abs(c[n].v), controller_service::kTurnToLookBelow) << n;  // in place
    turned += c[n].w * 0.01;
  }
  // Toward where it was (2.9 rad away), then about that bearing: the net
  // turn ends near 2.9 rad; turning in place ends after one full turn.
  EXPECT_NEAR(turned, 2.9, 0.1);
  EXPECT_NEAR((last - first + 1) * 0.01 * rate, 2.0 * M_PI, 0.05);
  EXPECT_LT(std::abs(c.back().w), 0.05);
  EXPECT_EQ(f.mode(), controller_service::Mode::Stopped);
}

TEST(ControllerCore, DoesNotTurnForALeaderLostInFront) {
  const auto sc = scenario::parseScenario(kThree);
  controller_service::ControllerCore f(sc, 2);
  const auto c = loseLeaderAt(f, 0.2, 0.1);  // until just before kLookAroundAfter
  for (std::size_t n = 50; n < c.size(); ++n) EXPECT_LT(std::abs(c[n].w), 0.05) << n;
  EXPECT_EQ(f.mode(), controller_service::Mode::Stopped);
}

// Lost in front for kLookAroundAfter while frames keep coming: a robot nobody
// follows turns one full turn, toward the side it was last seen on; with the
// camera dead, or with a follower of its own (robot 2 of kThree), it stays still.
TEST(ControllerCore, LooksRoundForALeaderLostInFrontForLong) {
  const auto pair = scenario::parseScenario(R"(name: pair
time: {dt: 0.01, duration: 10, measurement_period: 0.03}
robots:
  - {id: 1, pose: [0, 0, 0], trajectory: {type: line, v: 0.3}}
  - {id: 2, pose: [-1.2, -0.9, 0], follow: {leader: 1, ell: 1.2, alpha_deg: 45}}
)");
  controller_service::ControllerCore f(pair, 2);
  const auto c = loseLeaderAt(f, 0.2, 0.1, 10.0);
  const int start = static_cast<int>(std::lround(controller_service::kLookAroundAfter / 0.01));
  double turned = 0.0;
  for (int n = 50; n < static_cast<int>(c.size()); ++n) {
    if (n < start) {
      EXPECT_LT(std::abs(c[n].w), 0.05) << n;
    }
    turned += c[n].w * 0.01;
  }
  EXPECT_NEAR(turned, 2.0 * M_PI, 0.15);  // counter-clockwise (beta = 0.3 > 0), one way round
  EXPECT_LT(std::abs(c.back().w), 0.05);
  controller_service::ControllerCore blind(pair, 2);
  const auto b = loseLeaderAt(blind, 0.2, 0.1, 10.0, 2.0);  // no frame after 2 s
  for (std::size_t n = 50; n < b.size(); ++n) EXPECT_LT(std::abs(b[n].w), 0.05) << n;
  const auto three = scenario::parseScenario(kThree);  // outlives the core, which keeps a reference
  controller_service::ControllerCore followed(three, 2);
  const auto k = loseLeaderAt(followed, 0.2, 0.1, 10.0);
  for (std::size_t n = 50; n < k.size(); ++n) EXPECT_LT(std::abs(k[n].w), 0.05) << n;
}

TEST(ControllerCore, PsfbWithDualUkfLeaderVelocitiesConverges) {
  std::string text = kThree;
  text.replace(text.find("robots:"), 7, "defaults:\n  law: {type: psfb}\nrobots:");
  const auto sc = scenario::parseScenario(text);
  ASSERT_EQ(sc.robot(2).law.kind, control::LawKind::Psfb);
  const auto err = closeLoop(sc, 8.0, [](double, int, int) { return false; });
  EXPECT_LT(err.at(2), 0.05) << "lf follower, PSFB";
  EXPECT_LT(err.at(3), 0.05) << "2lf follower, PSFB";
}

namespace {
// Follower 2's place, 1 m behind its leader 1, lies past robot 9, a leader
// that stands in the way (not one of 2's leaders).
const char* kInTheWay = R"(name: in-the-way
seed: 3
time: {dt: 0.01, duration: 8, measurement_period: 0.03}
robots:
  - {id: 1, pose: [3, 0.2, 0], speed: 0.5, trajectory: {type: line, v: 0.5}}
  - {id: 2, pose: [0, 0, 0], speed: 0.5, follow: {leader: 1, ell: 1.0, alpha: 0}}
  - {id: 9, pose: [2, 0, 0], trajectory: {type: profile, points: [[0, 0, 0], [100, 0, 0]]}}
)";

// Closest approach of robots 2 and 9 over `seconds`, every robot's core in
// the loop with oracle frames (every robot in view); `safety_ticks`: ticks
// robot 2's filter was active.
double closestTo9(const scenario::Scenario& sc, double seconds, int* safety_ticks,
                  std::string* status_seen) {
  world::World w(setupOf(sc));
  std::map<int, controller_service::ControllerCore> cores;
  for (const auto& r : sc.robots) cores.emplace(r.id, controller_service::ControllerCore(sc, r.id));
  double closest = 1e9;
  for (int n = 0; n * sc.time.dt < seconds; ++n) {
    const double t = n * sc.time.dt;
    const auto truth = w.truth();
    for (auto& [id, core] : cores) {
      const Frame frame = oracleFrame(n, truth, id, w);
      const auto odo = w.odometry(id);
      const control::Command c = core.step(t, odo.v, odo.w, frame);
      if (id == 2 && core.safety().active) {
        ++*safety_ticks;
        *status_seen = core.statusText();
      }
      w.setCommand(id, c.v, c.w);
    }
    w.advance();
    closest = std::min(closest, (w.truth(2).pose.position() - w.truth(9).pose.position()).norm());
  }
  return closest;
}
}  // namespace

TEST(ControllerCore, FollowerKeepsClearOfARobotThatIsNotItsLeader) {
  const auto sc = scenario::parseScenario(kInTheWay);
  int ticks = 0;
  std::string status;
  const double closest = closestTo9(sc, 8.0, &ticks, &status);
  EXPECT_GE(closest, sc.safety.distance - 0.02);
  EXPECT_GT(ticks, 0);
  EXPECT_NE(status.find("(safety)"), std::string::npos) << status;
  // A formation leader runs no filter: it has no camera.
  EXPECT_FALSE(controller_service::ControllerCore(sc, 1).safety().active);
}

TEST(ControllerCore, WithoutTheSafetySectionOffTheFollowerDrivesThrough) {
  const auto sc =
      scenario::parseScenario(std::string(kInTheWay) + "safety: {enabled: false}\n");
  int ticks = 0;
  std::string status;
  EXPECT_LT(closestTo9(sc, 8.0, &ticks, &status), 0.5);
  EXPECT_EQ(ticks, 0);
}

TEST(ControllerCore, DelayedActuationConvergesWithCommandsAppliedTwoTicksLate) {
  // Commands reach the robot 20 ms (two ticks) after they were computed, as
  // over a link that delays them (swarm up --delay): with delayed actuation
  // the law integrates on what it sent, and both followers still converge.
  const auto sc = scenario::parseScenario(kThree);
  world::World w(setupOf(sc));
  std::map<int, controller_service::ControllerCore> cores;
  for (const auto& r : sc.robots) {
    cores.emplace(r.id, controller_service::ControllerCore(sc, r.id));
    cores.at(r.id).setDelayedActuation(true);
  }
  std::map<int, std::deque<control::Command>> on_the_way;
  for (int n = 0; n < 800; ++n) {
    const double t = n * sc.time.dt;
    const auto truth = w.truth();
    for (auto& [id, core] : cores) {
      const Frame frame = oracleFrame(n, truth, id, w);
      const auto odo = w.odometry(id);
      auto& q = on_the_way[id];
      q.push_back(core.step(t, odo.v, odo.w, frame));
      if (q.size() > 2) {
        w.setCommand(id, q.front().v, q.front().w);
        q.pop_front();
      }
    }
    w.advance();
  }
  const auto err = threeErrors(w);
  EXPECT_LT(err.at(2), 0.05);
  EXPECT_LT(err.at(3), 0.05);
}

// A waypoint leader restarted mid-run: the odometry's pose (robot1/odom,
// origin the start pose) is where it is, and it goes on with the leg it is on.
TEST(ControllerCore, RestartedWaypointLeaderGoesOnFromItsOdometryPose) {
  const auto sc = scenario::parseScenario(R"(name: resume
time: {dt: 0.01, duration: 20}
robots:
  - {id: 1, pose: [1, 2, 0.5], trajectory: {type: waypoints, v: 1.0, points: [[5, 2], [5, 8], [0, 8]]}}
)");
  const core::Pose2 start{1.0, 2.0, 0.5};
  const core::Pose2 here{5.0, 5.0, M_PI / 2};  // half way up the second leg, heading along it
  controller_service::ControllerCore fresh(sc, 1);
  controller_service::ControllerCore restarted(sc, 1);
  restarted.resume(core::relative(start, here));
  EXPECT_NEAR(restarted.deadReckoned().x, 5.0, 1e-12);
  EXPECT_NEAR(restarted.deadReckoned().y, 5.0, 1e-12);
  EXPECT_NEAR(restarted.deadReckoned().theta, M_PI / 2, 1e-12);
  // Heading for (5, 8): straight on at cruise speed. Without the odometry pose
  // it would believe itself at the start and steer for (5, 2).
  const control::Command c = restarted.step(10.0, 1.0, 0.0, std::nullopt);
  EXPECT_NEAR(c.w, 0.0, 1e-6);
  EXPECT_NEAR(c.v, 1.0, 1e-6);
  const control::Command f = fresh.step(10.0, 1.0, 0.0, std::nullopt);
  EXPECT_LT(f.w, -0.05);  // turning right, toward (5, 2)
}
