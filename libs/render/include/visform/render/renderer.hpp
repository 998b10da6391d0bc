#pragma once
// Offscreen OpenGL renderer of a robot's camera view (§4.3.1–4.3.2): EGL with
// no window (Mesa llvmpipe without a GPU), a depth buffer, mipmapped marker
// textures, and the optional effects of effects.hpp.
//
//   render::Renderer r(render::RendererConfig{640, 480});
//   render::CameraSpec cam{render::Intrinsics::fromFov(640, 480, deg2rad(60)),
//                          render::cameraWorldPose(pose, mount, pan)};
//   cv::Mat img = r.render(scene, cam);  // mono8
//
// Each Renderer owns its EGL context; several may live in one process. A
// Renderer is not thread-safe: use each from one thread at a time (one per
// thread is simplest). render() makes its context current on the calling
// thread and releases it before returning.

#include <memory>
#include <opencv2/core.hpp>
#include <optional>

#include "visform/core/rng.hpp"
#include "visform/render/camera.hpp"
#include "visform/render/effects.hpp"
#include "visform/render/scene.hpp"

namespace visform::render {

enum class PixelFormat {
  Mono8,  // CV_8UC1: the green channel, as §4.2.2's grayscale conversion
  Rgb8,   // CV_8UC3 in R, G, B order (sensor_msgs "rgb8"), not OpenCV's BGR
};

struct RendererConfig {
  int width = 640;
  int height = 480;
  // MSAA samples per pixel (0 or 1 = off) for anti-aliased edges. Off by
  // default: 4 samples cost ~6 ms more CPU per 640x480 frame on llvmpipe.
  int samples = 0;
  int marker_px_per_cell = 32;  // marker texture resolution (texels per code cell)
};

struct CameraSpec {
  Intrinsics intrinsics;
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();  // OpenCV axes
  PixelFormat format = PixelFormat::Mono8;
  double near_clip = 0.02;        // m
  double far_clip = 100.0;        // m
  std::optional<int> hide_robot;  // the camera's own robot, not drawn
  // Readout window (a camera's area of interest): only these pixels are
  // drawn and read, and the image is the window's size. Fragments are most
  // of a frame's cost, so a tracker that needs a part of the view asks for
  // that part. Clipped to the image; unset or empty after clipping = whole.
  std::optional<cv::Rect> window;
};

class Renderer {
 public:
  // Throws core::Error with the EGL/GL reason when no context can be made.
  explicit Renderer(const RendererConfig& config = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;

  const RendererConfig& config() const;
  // The GL_RENDERER string (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
  std::string glRenderer() const;

  // Renders without effects.
  cv::Mat render(const Scene& scene, const CameraSpec& camera);
  // Renders with effects; `rng` is advanced only when an effect is random.
  cv::Mat render(const Scene& scene, const CameraSpec& camera, const Effects& effects,
                 core::Rng& rng);
  // The same into `out`: when it already has the frame's size and type and
  // is continuous, the pixels are written into its own buffer (which may be
  // someone else's, e.g. a message's: no copy); else it is reallocated.
  void renderInto(const Scene& scene, const CameraSpec& camera, const Effects& effects,
                  core::Rng& rng, cv::Mat& out);

  // Camera-frame depth z (m) of every pixel of the last render (of its
  // window), CV_32FC1; +infinity where only background was drawn. Read on
  // demand (costs a readback).
  cv::Mat lastDepth();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace visform::render
