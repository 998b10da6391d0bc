#pragma once
// Shared set-up of the renderer tests: one Renderer per test binary, skipped
// (not crashed) when EGL cannot be initialised on the machine; under CI=true
// failed instead, so that a CI machine without EGL cannot pass silently.

#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>

#include "visform/core/angles.hpp"
#include "visform/core/error.hpp"
#include "visform/render/renderer.hpp"

namespace visform::render::testing {

// CI=true (as CI services set it): a test that cannot run must fail, not skip.
inline bool skipsFail() {
  const char* ci = std::getenv("CI");
  if (ci == nullptr) return false;
  const std::string v(ci);
  return v == "true" || v == "TRUE" || v == "True" || v == "1" || v == "yes";
}

// Skips the current test (from SetUp or a test body) with the reason, or fails
// it when skipsFail(). A fatal failure in SetUp keeps the test body from running.
#define VISFORM_SKIP_OR_FAIL_IN_CI(why)                                               \
  do {                                                                                \
    if (::visform::render::testing::skipsFail()) {                                    \
      FAIL() << (why) << " (CI=true: a skipped test is a failure)";                   \
    } else {                                                                          \
      GTEST_SKIP() << (why);                                                          \
    }                                                                                 \
  } while (0)

inline Renderer* sharedRenderer(std::string* why = nullptr) {
  static std::unique_ptr<Renderer> r;
  static std::string error;
  static bool tried = false;
  if (!tried) {
    tried = true;
    try {
      r = std::make_unique<Renderer>(RendererConfig{});
    } catch (const core::Error& e) {
      error = e.what();
    }
  }
  if (why != nullptr) *why = error;
  return r.get();
}

class RenderTest : public ::testing::Test {
 public:
  void SetUp() override {
    std::string why;
    renderer = sharedRenderer(&why);
    if (renderer == nullptr) VISFORM_SKIP_OR_FAIL_IN_CI("no EGL/OpenGL here: " + why);
  }

  // A camera at the origin, 0.28 m high (the default marker centre height),
  // looking along +x.
  static CameraSpec camera(PixelFormat format = PixelFormat::Mono8) {
    CameraSpec cam;
    cam.intrinsics = Intrinsics::fromFov(640, 480, core::deg2rad(60.0));
    cam.world_from_camera = cameraWorldPose(core::Pose2{}, CameraMount{}, 0.0);
    cam.format = format;
    return cam;
  }

  // One robot at (x, y) turned by `yaw` away from the camera: yaw = 0 shows
  // its rear face (side 4) square-on.
  static SceneRobot robotAt(int id, double x, double y, double yaw = 0.0) {
    SceneRobot r;
    r.id = id;
    r.pose = core::Pose2{x, y, yaw};
    return r;
  }

  static Scene plainScene() {
    Scene s;
    s.floor.visible = false;
    return s;
  }

  Renderer* renderer = nullptr;
};

// Pixel of a point of robot `r`'s frame.
inline Eigen::Vector2d pixelOf(const CameraSpec& cam, const SceneRobot& r,
                               const Eigen::Vector3d& pRobot) {
  return *project(cam.intrinsics, cam.world_from_camera, robotToWorld(r.pose) * pRobot);
}

}  // namespace visform::render::testing
