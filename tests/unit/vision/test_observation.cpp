// Formation variables against the control definitions (eq 5.1–5.3), and the
// render -> detect -> pose round trip.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "visform/core/angles.hpp"
#include "visform/core/rng.hpp"
#include "visform/render/camera.hpp"
#include "visform/render/renderer.hpp"
#include "visform/vision/detector.hpp"
#include "visform/vision/observation.hpp"

namespace visform::vision {
namespace {

struct Truth {
  double ell, alpha, theta;
};

// eq 5.1–5.3 with the camera d ahead of the follower's axle.
Truth controlDefinitions(const core::Pose2& leader, const core::Pose2& follower, double d) {
  const Eigen::Vector2d pc = follower.ahead(d);
  const double dx = leader.x - pc.x(), dy = leader.y - pc.y();
  const double zeta = std::atan2(dy, dx);
  return {std::hypot(dx, dy), core::wrapAngle(zeta - leader.theta),
          core::wrapAngle(leader.theta - follower.theta)};
}

RigidPose leaderInCamera(const core::Pose2& leader, const core::Pose2& follower,
                         const render::CameraMount& mount, double pan) {
  const Eigen::Isometry3d T =
      render::cameraWorldPose(follower, mount, pan).inverse() * render::robotToWorld(leader);
  return {T.linear(), T.translation()};
}

TEST(FormationVariables, MatchControlDefinitions) {
  core::Rng rng(201);
  for (int k = 0; k < 500; ++k) {
    const core::Pose2 follower{rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-3.1, 3.1)};
    const core::Pose2 leader{rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-3.1, 3.1)};
    const render::CameraMount mount{rng.uniform(0.0, 0.2), rng.uniform(0.1, 0.4),
                                    rng.uniform(-0.3, 0.3)};
    const double pan = rng.uniform(-1.5, 1.5);
    const CameraModel cam{Eigen::Matrix3d::Identity(), mount.d, mount.height, mount.tilt};
    const FormationVariables v =
        formationVariables(leaderInCamera(leader, follower, mount, pan), cam, pan);
    const Truth t = controlDefinitions(leader, follower, mount.d);
    EXPECT_NEAR(v.ell, t.ell, 1e-9);
    EXPECT_NEAR(core::angleDiff(v.alpha, t.alpha), 0.0, 1e-9);
    EXPECT_NEAR(core::angleDiff(v.theta, t.theta), 0.0, 1e-9);
    // eq 4.3 and 4.4.
    EXPECT_NEAR(core::angleDiff(v.alpha, v.theta_t - v.theta_m), 0.0, 1e-9);
    EXPECT_NEAR(core::angleDiff(v.theta, pan + v.theta_m), 0.0, 1e-9);
    // eq 4.2 in the levelled camera frame (the tilt undone about camera x).
    const Eigen::Vector3d lev = Eigen::AngleAxisd(-mount.tilt, Eigen::Vector3d::UnitX()) * v.pc;
    if (lev.z() > 0) {
      EXPECT_NEAR(core::angleDiff(v.theta_t, std::atan2(-lev.x(), lev.z())), 0.0, 1e-9);
    }
  }
}

struct RoundTripStats {
  std::vector<double> ell, alpha, theta;
  int seen = 0, total = 0, wrong = 0;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// Render a leader at a random relative pose, detect, estimate, and compare
// with eq 5.1–5.3 computed from the ground truth.
RoundTripStats roundTrip(PoseMethod method, int frames, std::uint64_t seed) {
  core::Rng rng(seed);
  render::Renderer renderer(render::RendererConfig{640, 480});
  const auto intr = render::Intrinsics::fromFov(640, 480, core::deg2rad(60));
  const render::CameraMount mount{0.1, 0.28, 0.0};
  const CameraModel cam{intr.K(), mount.d, mount.height, mount.tilt};
  Detector det;
  RobotObserver observer(markers::OctagonGeometry{},
                         ObserverConfig{.method = method, .seed_frames = 0});
  RoundTripStats s;
  for (int k = 0; k < frames; ++k) {
    const core::Pose2 follower{0, 0, rng.uniform(-3.1, 3.1)};
    const double pan = rng.uniform(-0.5, 0.5);
    const double range = rng.uniform(0.5, 3.0);
    const double bearing = rng.uniform(-0.35, 0.35);  // within the 60 degree FOV
    const Eigen::Vector2d pc = follower.ahead(mount.d);
    const double zeta = follower.theta + pan + bearing;
    core::Pose2 leader{pc.x() + range * std::cos(zeta), pc.y() + range * std::sin(zeta), 0.0};
    // Relative heading in +-60 degrees: the leader mostly shows its back.
    leader.theta = core::wrapAngle(follower.theta + rng.uniform(-1.05, 1.05));
    render::Scene scene;
    render::SceneRobot r;
    r.id = 5;
    r.pose = leader;
    scene.robots.push_back(r);
    render::CameraSpec spec;
    spec.intrinsics = intr;
    spec.world_from_camera = render::cameraWorldPose(follower, mount, pan);
    const cv::Mat img = renderer.render(scene, spec);
    const auto obs = observer.observe(det.detect(img), cam, pan);
    ++s.total;
    for (const auto& o : obs) {
      if (o.robot != 5) {
        ++s.wrong;
        continue;
      }
      ++s.seen;
      const Truth t = controlDefinitions(leader, follower, mount.d);
      s.ell.push_back(std::abs(o.vars.ell - t.ell) / t.ell);
      s.alpha.push_back(std::abs(core::angleDiff(o.vars.alpha, t.alpha)));
      s.theta.push_back(std::abs(core::angleDiff(o.vars.theta, t.theta)));
    }
  }
  return s;
}

class RenderRoundTrip : public ::testing::TestWithParam<PoseMethod> {};

TEST_P(RenderRoundTrip, DetectAndEstimateMatchGroundTruth) {
  const RoundTripStats s = roundTrip(GetParam(), 60, 301);
  EXPECT_EQ(s.wrong, 0);
  EXPECT_GE(s.seen, 0.95 * s.total) << s.seen << "/" << s.total;
  const double ell = median(s.ell), alpha = core::rad2deg(median(s.alpha)),
               theta = core::rad2deg(median(s.theta));
  std::cout << toString(GetParam()) << ": seen " << s.seen << "/" << s.total
            << ", median |ell err| " << 100 * ell << " %, |alpha err| " << alpha
            << " deg, |theta err| " << theta << " deg\n";
  EXPECT_LT(ell, 0.01);
  EXPECT_LT(alpha, 1.0);
  EXPECT_LT(theta, 3.0);
}

INSTANTIATE_TEST_SUITE_P(Methods, RenderRoundTrip,
                         ::testing::Values(PoseMethod::Posit, PoseMethod::Pra, PoseMethod::Lowe),
                         [](const ::testing::TestParamInfo<PoseMethod>& p) {
                           return std::string(toString(p.param));
                         });

}  // namespace
}  // namespace visform::vision
