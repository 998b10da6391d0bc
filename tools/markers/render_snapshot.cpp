// visform-render-snapshot: renders one synthetic camera frame (libs/render)
// of robots at given poses to a PNG, for figures and for looking at what a
// robot's camera sees.
//
//   visform-render-snapshot --robot 1,1.5,0.2,0 --robot 2,3,-0.5,0.5,tag36h11 --out view.png

#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "visform/cli/program.hpp"
#include "visform/core/angles.hpp"
#include "visform/core/error.hpp"
#include "visform/render/renderer.hpp"

namespace {

using namespace visform;

std::vector<std::string> splitCommas(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

double number(const std::string& text, const std::string& what) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size()) return v;
  } catch (const std::exception&) {
  }
  throw core::InputError(what + ": '" + text + "' is not a number");
}

// "id,x,y,theta[,family]"
render::SceneRobot parseRobot(const std::string& spec) {
  const auto f = splitCommas(spec);
  if (f.size() != 4 && f.size() != 5) {
    throw core::InputError("--robot '" + spec + "': expected id,x,y,theta[,family]");
  }
  render::SceneRobot r;
  r.id = static_cast<int>(number(f[0], "--robot " + spec + " id"));
  r.pose = core::Pose2{number(f[1], "--robot x"), number(f[2], "--robot y"),
                       number(f[3], "--robot theta")};
  if (f.size() == 5) r.family = markers::parseFamily(f[4]);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  cli::Program program("visform-render-snapshot",
                       "Renders one synthetic camera frame of robots at given poses to a PNG.");
  CLI::App& app = program.app();
  std::vector<std::string> robots;
  std::string camera = "0,0,0";
  std::string out = "snapshot.png";
  double pan = 0.0;
  render::CameraMount mount;
  int width = 640;
  int height = 480;
  double hfovDeg = 60.0;
  bool rgb = false;
  bool noFloor = false;
  render::Effects fx;
  std::uint64_t seed = 1;
  app.add_option("--robot", robots,
                 "id,x,y,theta[,family] (repeatable; family visform|tag36h11|aruco4x4_50)")
      ->required();
  app.add_option("--camera", camera, "pose x,y,theta of the robot carrying the camera");
  app.add_option("--pan", pan, "camera pan angle, rad");
  app.add_option("--d", mount.d, "camera distance ahead of the axle, m")->check(cli::nonNegative());
  app.add_option("--mount-height", mount.height, "camera height above the floor, m")
      ->check(cli::positive());
  app.add_option("--tilt", mount.tilt, "camera tilt down, rad");
  app.add_option("--width", width, "image width")->check(cli::positive());
  app.add_option("--height", height, "image height")->check(cli::positive());
  app.add_option("--hfov", hfovDeg, "horizontal field of view, degrees")
      ->check(cli::inRange(1.0, 170.0));
  app.add_flag("--rgb", rgb, "rgb8 instead of mono8");
  app.add_flag("--no-floor", noFloor, "leave the floor out");
  app.add_option("--fog", fx.fog_density, "fog density, 1/m")->check(cli::nonNegative());
  app.add_option("--noise", fx.noise_stddev, "pixel noise sigma, grey levels")
      ->check(cli::nonNegative());
  app.add_option("--blur", fx.blur_sigma, "blur sigma, px")->check(cli::nonNegative());
  app.add_option("--gain", fx.gain, "lighting gain")->check(cli::positive());
  app.add_option("--offset", fx.offset, "lighting offset, grey levels");
  app.add_option("--seed", seed, "noise seed");
  app.add_option("--out", out, "output PNG");
  return program.run(argc, argv, [&] {
    render::Scene scene;
    scene.floor.visible = !noFloor;
    for (const auto& spec : robots) scene.robots.push_back(parseRobot(spec));
    const auto c = splitCommas(camera);
    if (c.size() != 3) throw core::InputError("--camera '" + camera + "': expected x,y,theta");
    const core::Pose2 self{number(c[0], "--camera x"), number(c[1], "--camera y"),
                           number(c[2], "--camera theta")};
    render::RendererConfig config;
    config.width = width;
    config.height = height;
    render::Renderer renderer(config);
    render::CameraSpec cam;
    cam.intrinsics = render::Intrinsics::fromFov(width, height, core::deg2rad(hfovDeg));
    cam.world_from_camera = render::cameraWorldPose(self, mount, pan);
    cam.format = rgb ? render::PixelFormat::Rgb8 : render::PixelFormat::Mono8;
    core::Rng rng(seed);
    cv::Mat img = renderer.render(scene, cam, fx, rng);
    if (rgb) cv::cvtColor(img, img, cv::COLOR_RGB2BGR);  // imwrite expects BGR
    if (!cv::imwrite(out, img)) throw core::Error(out + ": cannot write PNG");
    std::printf("%s: %dx%d %s, K = [%.2f 0 %.2f; 0 %.2f %.2f; 0 0 1]\n", out.c_str(), width, height,
                rgb ? "rgb8" : "mono8", cam.intrinsics.fx, cam.intrinsics.cx, cam.intrinsics.fy,
                cam.intrinsics.cy);
    return cli::kExitOk;
  });
}
