#include "camera_stage.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "visform/core/angles.hpp"
#include "visform/core/error.hpp"
#include "visform/dds/time.hpp"
#include "visform/render/renderer.hpp"
#include "visform/scenario/markers.hpp"

namespace visform::world {

struct CameraStage::Impl {
  render::Renderer renderer;
  render::Scene scene;
  render::Intrinsics intrinsics;
  render::Effects effects;
  std::map<int, render::CameraMount> mounts;
  // Image noise per camera: a robot's frames are the same whichever of the
  // world's render threads draws them (lockstep stays deterministic).
  std::map<int, core::Rng> rngs;
  // The message every frame of this stage is drawn into (render() returns it):
  // its buffer keeps its size, so a frame costs no allocation and no copy.
  sensor_msgs::msg::dds_::Image_ frame;

  explicit Impl(const scenario::Scenario& sc)
      : renderer(render::RendererConfig{sc.camera.width, sc.camera.height}),
        intrinsics(render::Intrinsics::fromFov(sc.camera.width, sc.camera.height,
                                               core::deg2rad(sc.camera.hfov_deg))) {
    const core::Rng base = core::Rng(sc.seed).fork(0xCA3E7A);
    const markers::OctagonGeometry geometry = scenario::markerGeometry(sc);
    const markers::Family family = scenario::markerFamily(sc);
    for (const auto& r : sc.robots) {
      render::SceneRobot sr;
      sr.id = r.id;
      sr.body.length = r.body.length;
      sr.body.width = r.body.width;
      sr.body.height = r.body.height;
      sr.body.centre_x = 0.0;  // the scenario's box is centred on the axle, as the physics hull
      sr.markers = geometry;
      sr.family = family;
      scene.robots.push_back(sr);
      mounts[r.id] = render::CameraMount{r.limits.d, sc.camera.mount_height, 0.0};
      rngs.emplace(r.id, base.fork(static_cast<std::uint64_t>(r.id)));
    }
    effects.fog_density = sc.camera.fog;
    effects.gain = sc.camera.gain;
    effects.offset = sc.camera.offset;
    effects.blur_sigma = sc.camera.blur_sigma;
    effects.noise_stddev = sc.camera.noise_sigma;
  }
};

CameraStage::CameraStage(const scenario::Scenario& sc)
    : sc_(sc), impl_(std::make_unique<Impl>(sc)) {}

const sensor_msgs::msg::dds_::Image_& CameraStage::render(int id,
                                                          const std::vector<RobotTruth>& truth,
                                                          std::int64_t stamp_ns,
                                                          const Window& window,
                                                          FrameFate fate) {
  auto& im = *impl_;
  if (fate == FrameFate::Drop) {
    // A frame lost on the way: the vision service gets an empty image, which
    // it answers as one with nothing seen (lockstep goes on).
    sensor_msgs::msg::dds_::Image_& msg = im.frame;
    msg.data().clear();
    msg.header().stamp(dds::toTime(stamp_ns));
    msg.header().frame_id("robot" + std::to_string(id) + "/camera");
    msg.height(0);
    msg.width(0);
    msg.step(0);
    return msg;
  }
  core::Pose2 self;
  double pan = 0.0;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    im.scene.robots[k].pose = truth[k].pose;
    if (truth[k].id == id) {
      self = truth[k].pose;
      pan = truth[k].pan;
    }
  }
  render::CameraSpec cam;
  cam.intrinsics = im.intrinsics;
  cam.world_from_camera = render::cameraWorldPose(self, im.mounts.at(id), pan);
  cam.format = sc_.camera.rgb ? render::PixelFormat::Rgb8 : render::PixelFormat::Mono8;
  cam.hide_robot = id;
  const Window w = clipWindow(window, sc_.camera.width, sc_.camera.height);
  int rows = sc_.camera.height, cols = sc_.camera.width;
  if (!w.whole()) {
    cam.window = cv::Rect(static_cast<int>(w.x), static_cast<int>(w.y), static_cast<int>(w.width),
                          static_cast<int>(w.height));
    rows = static_cast<int>(w.height);
    cols = static_cast<int>(w.width);
  }
  const int channels = sc_.camera.rgb ? 3 : 1;
  const std::size_t step = static_cast<std::size_t>(cols) * static_cast<std::size_t>(channels);
  sensor_msgs::msg::dds_::Image_& msg = im.frame;
  msg.data().resize(step * static_cast<std::size_t>(rows));
  // The renderer draws straight into the message's bytes.
  cv::Mat img(rows, cols, CV_8UC(channels), msg.data().data(), step);
  im.renderer.renderInto(im.scene, cam, im.effects, im.rngs.at(id), img);
  if (img.data != msg.data().data()) throw core::Error("world: frame not drawn into its message");
  if (fate == FrameFate::Blind) std::fill(msg.data().begin(), msg.data().end(), std::uint8_t{0});
  msg.header().stamp(dds::toTime(stamp_ns));
  msg.header().frame_id("robot" + std::to_string(id) + "/camera");
  msg.height(static_cast<std::uint32_t>(rows));
  msg.width(static_cast<std::uint32_t>(cols));
  msg.encoding(sc_.camera.rgb ? "rgb8" : "mono8");
  msg.is_bigendian(0);
  msg.step(static_cast<std::uint32_t>(step));
  return msg;
}

void CameraStage::warmUp() {
  auto& im = *impl_;
  for (std::size_t k = 0; k < im.scene.robots.size() && k < sc_.robots.size(); ++k)
    im.scene.robots[k].pose = sc_.robots[k].pose;
  core::Rng scratch(0);  // not a camera's stream: the run's frames stay what they were
  cv::Mat out;
  for (const auto& r : sc_.robots) {
    render::CameraSpec cam;
    cam.intrinsics = im.intrinsics;
    cam.world_from_camera = render::cameraWorldPose(r.pose, im.mounts.at(r.id), 0.0);
    cam.format = sc_.camera.rgb ? render::PixelFormat::Rgb8 : render::PixelFormat::Mono8;
    cam.hide_robot = r.id;
    im.renderer.renderInto(im.scene, cam, im.effects, scratch, out);
  }
}

CameraStage::~CameraStage() = default;

sensor_msgs::msg::dds_::CameraInfo_ CameraStage::info(int id) const {
  const int w = sc_.camera.width, h = sc_.camera.height;
  const double f = (w / 2.0) / std::tan(core::deg2rad(sc_.camera.hfov_deg) / 2.0);
  const double cx = (w - 1) / 2.0, cy = (h - 1) / 2.0;
  sensor_msgs::msg::dds_::CameraInfo_ msg;
  msg.header().frame_id("robot" + std::to_string(id) + "/camera");
  msg.height(static_cast<std::uint32_t>(h));
  msg.width(static_cast<std::uint32_t>(w));
  msg.distortion_model("plumb_bob");
  msg.d({0, 0, 0, 0, 0});
  msg.k({f, 0, cx, 0, f, cy, 0, 0, 1});
  msg.r({1, 0, 0, 0, 1, 0, 0, 0, 1});
  msg.p({f, 0, cx, 0, 0, f, cy, 0, 0, 0, 1, 0});
  return msg;
}

}  // namespace visform::world
