#pragma once
// Seeded bench scenes: robots in front of a follower's camera at known
// poses, with the ground truth the metrics need.

#include <string>
#include <vector>

#include "visform/core/rng.hpp"
#include "visform/core/se2.hpp"
#include "visform/render/camera.hpp"
#include "visform/render/effects.hpp"
#include "visform/render/scene.hpp"

namespace visform::bench {

enum class Condition { Clean, Noise5, Fog, Lighting };
inline constexpr int kConditionCount = 4;
const char* conditionName(Condition c);

enum class Layout { Single, Three, Seven };
const char* layoutName(Layout l);

struct PlacedRobot {
  int id = 0;
  core::Pose2 pose;
  double range = 0.0;                    // camera to the octagon's nearest face plane (m)
  double relative_heading = 0;            // theta_i - theta_k (rad)
  double ell = 0, alpha = 0, theta = 0;  // eq 5.1–5.3 ground truth
};

struct BenchScene {
  Layout layout = Layout::Single;
  Condition condition = Condition::Clean;
  std::vector<PlacedRobot> robots;
  render::Effects effects;
  std::uint64_t noise_seed = 0;
};

struct BenchCamera {
  core::Pose2 follower{0.0, 0.0, 0.0};
  render::CameraMount mount{0.1, 0.28, 0.0};
  double pan = 0.0;
  render::Intrinsics intrinsics = render::Intrinsics::fromFov(640, 480, 1.0471975511965976);
  int width = 640, height = 480;
};

// Frame k's scene: layouts cycle single, single, three, seven; conditions
// cycle every four frames. Robot ids are drawn from 0..idRange-1 (all
// families hold 10 robots; visform holds 44). Robots never overlap
// (robotsOverlap): a position that would put one inside another is redrawn.
BenchScene makeScene(int frame, core::Rng& rng, const BenchCamera& cam, int idRange);

// The render::Scene of a bench scene with every robot wearing `family`.
render::Scene toRenderScene(const BenchScene& s, markers::Family family);

// The octagon's axis on the floor (world frame).
Eigen::Vector2d octagonAxis(const PlacedRobot& robot);

// Could the two robots' bodies or octagons touch? (Conservative: a circle
// about each octagon axis holding the whole footprint.)
bool robotsOverlap(const PlacedRobot& a, const PlacedRobot& b);

// Is side `face` of `robot` turned towards the camera (normal within 90 deg)?
bool faceTowardsCamera(const PlacedRobot& robot, int face, const BenchCamera& cam);

}  // namespace visform::bench
