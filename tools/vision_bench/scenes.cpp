#include "scenes.hpp"

#include <algorithm>
#include <cmath>

#include "visform/core/angles.hpp"
#include "visform/core/error.hpp"
#include "visform/markers/octagon_geometry.hpp"

namespace visform::bench {

const char* conditionName(Condition c) {
  switch (c) {
    case Condition::Clean:
      return "clean";
    case Condition::Noise5:
      return "noise5";
    case Condition::Fog:
      return "fog";
    case Condition::Lighting:
      return "lighting";
  }
  return "?";
}

const char* layoutName(Layout l) {
  switch (l) {
    case Layout::Single:
      return "1";
    case Layout::Three:
      return "3";
    case Layout::Seven:
      return "7";
  }
  return "?";
}

namespace {

constexpr double kMinRange = 0.3, kMaxRange = 5.0;  // camera to marker plane (m)
constexpr double kFogDensity = 0.2;                 // 1/m: 45 % contrast left at 4 m

// Places a robot whose octagon axis is `range + apothem` from the camera at
// `bearing` (camera frame), with relative heading `rel`.
PlacedRobot place(int id, double range, double bearing, double rel, const BenchCamera& cam) {
  const markers::OctagonGeometry g;
  const Eigen::Vector2d pc = cam.follower.ahead(cam.mount.d);
  const double zeta = cam.follower.theta + cam.pan + bearing;
  const double axis = range + g.apothem;
  const Eigen::Vector2d centre = pc + axis * Eigen::Vector2d(std::cos(zeta), std::sin(zeta));
  PlacedRobot r;
  r.id = id;
  r.range = range;
  r.relative_heading = rel;
  const double th = core::wrapAngle(cam.follower.theta + rel);
  // The octagon axis sits at x = centre_x of the robot frame.
  const Eigen::Vector2d axle = centre - g.centre_x * Eigen::Vector2d(std::cos(th), std::sin(th));
  r.pose = core::Pose2{axle.x(), axle.y(), th};
  const double dx = axle.x() - pc.x(), dy = axle.y() - pc.y();
  r.ell = std::hypot(dx, dy);
  r.alpha = core::wrapAngle(std::atan2(dy, dx) - th);
  r.theta = core::wrapAngle(th - cam.follower.theta);
  return r;
}

// Largest |bearing| that keeps an octagon of radius ~0.25 m inside the view.
double maxBearing(double range, const BenchCamera& cam) {
  const double half = std::atan(0.5 * cam.width / cam.intrinsics.fx);
  const double axis = range + markers::OctagonGeometry{}.apothem;
  return std::max(0.0, half - std::atan(0.26 / axis) - 0.02);
}

// Radius of a circle about the octagon axis that holds the robot's whole
// footprint (body box and octagon): robots farther apart than twice this
// cannot touch.
double footprintRadius() {
  const markers::OctagonGeometry g;
  const render::RobotBody body;
  double r = g.apothem / std::cos(core::kPi / 8.0);  // octagon circumradius
  for (const double sx : {-0.5, 0.5}) {
    for (const double sy : {-0.5, 0.5}) {
      r = std::max(r, std::hypot(body.centre_x + sx * body.length - g.centre_x, sy * body.width));
    }
  }
  return r;
}

}  // namespace

Eigen::Vector2d octagonAxis(const PlacedRobot& r) {
  const double cx = markers::OctagonGeometry{}.centre_x;
  return {r.pose.x + cx * std::cos(r.pose.theta), r.pose.y + cx * std::sin(r.pose.theta)};
}

bool robotsOverlap(const PlacedRobot& a, const PlacedRobot& b) {
  return (octagonAxis(a) - octagonAxis(b)).norm() < 2.0 * footprintRadius();
}

namespace {

// Draws robots with `draw` until one does not overlap any robot already in
// `s` (solid bodies cannot interpenetrate; two octagons cut into each other
// make spliced "markers" that no real scene has).
template <typename Draw>
void placeApart(BenchScene& s, Draw draw) {
  constexpr int kAttempts = 1000;
  for (int a = 0; a < kAttempts; ++a) {
    const PlacedRobot r = draw();
    if (std::none_of(s.robots.begin(), s.robots.end(),
                     [&r](const PlacedRobot& o) { return robotsOverlap(r, o); })) {
      s.robots.push_back(r);
      return;
    }
  }
  throw core::Error("bench scene: no room for another robot");
}

}  // namespace

BenchScene makeScene(int frame, core::Rng& rng, const BenchCamera& cam, int idRange) {
  BenchScene s;
  static constexpr Layout kCycle[4] = {Layout::Single, Layout::Single, Layout::Three,
                                       Layout::Seven};
  s.layout = kCycle[frame % 4];
  s.condition = static_cast<Condition>((frame / 4) % kConditionCount);
  s.noise_seed = rng.engine()();
  switch (s.condition) {
    case Condition::Clean:
      break;
    case Condition::Noise5:
      s.effects.noise_stddev = 5.0;
      break;
    case Condition::Fog:
      s.effects.fog_density = kFogDensity;
      break;
    case Condition::Lighting:
      s.effects.gain = rng.uniform(0.5, 1.5);
      break;
  }
  std::vector<int> ids(idRange);
  for (int i = 0; i < idRange; ++i) ids[i] = i;
  std::shuffle(ids.begin(), ids.end(), rng.engine());
  const int n = s.layout == Layout::Single ? 1 : s.layout == Layout::Three ? 3 : 7;
  if (s.layout == Layout::Single) {
    const double range = rng.uniform(kMinRange, kMaxRange);
    const double b = maxBearing(range, cam);
    s.robots.push_back(place(ids[0], range, rng.uniform(-b, b),
                             rng.uniform(-0.5 * core::kPi, 0.5 * core::kPi), cam));
  } else if (s.layout == Layout::Three) {
    // Three robots side by side across the view, 1.2–4 m away.
    for (int i = 0; i < n; ++i) {
      placeApart(s, [&] {
        const double range = rng.uniform(1.2, 4.0);
        const double b = maxBearing(range, cam);
        const double bearing = std::clamp((i - 1) * 0.33 + rng.uniform(-0.04, 0.04), -b, b);
        return place(ids[i], range, bearing, rng.uniform(-1.2, 1.2), cam);
      });
    }
  } else {
    // Seven robots anywhere in view, none inside another: some hide parts of others.
    for (int i = 0; i < n; ++i) {
      placeApart(s, [&] {
        const double range = rng.uniform(0.8, kMaxRange);
        const double b = maxBearing(range, cam);
        return place(ids[i], range, rng.uniform(-b, b),
                     rng.uniform(-0.5 * core::kPi, 0.5 * core::kPi), cam);
      });
    }
  }
  return s;
}

render::Scene toRenderScene(const BenchScene& s, markers::Family family) {
  render::Scene scene;
  for (const auto& r : s.robots) {
    render::SceneRobot sr;
    sr.id = r.id;
    sr.pose = r.pose;
    sr.family = family;
    scene.robots.push_back(sr);
  }
  return scene;
}

bool faceTowardsCamera(const PlacedRobot& robot, int face, const BenchCamera& cam) {
  const markers::OctagonGeometry g;
  const markers::FaceFrame f = markers::faceFrame(g, face);
  const Eigen::Isometry3d world = render::robotToWorld(robot.pose);
  const Eigen::Vector3d c = world * f.centre;
  const Eigen::Vector3d n = world.linear() * f.normal;
  const Eigen::Vector3d eye =
      render::cameraWorldPose(cam.follower, cam.mount, cam.pan).translation();
  return n.dot(eye - c) > 0.0;
}

}  // namespace visform::bench
