// visform-render-bench: cost of one synthetic camera frame (libs/render) for
// scenes of 1, 3, 7 and 15 robots, mono8 and rgb8, whole and in a readout
// window (CameraSpec::window: the centred quarter of the image, about what a
// follower's vision asks for around its leaders). Prints a table with the
// window's cost as a ratio of the whole frame's, measured in the same run.
//
// Wall time depends on what else the machine runs; "cpu ms" (process CPU
// time, llvmpipe's worker threads included, divided by frames) does not.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <vector>

#include "visform/cli/program.hpp"
#include "visform/core/angles.hpp"
#include "visform/core/error.hpp"
#include "visform/render/renderer.hpp"

namespace {

using namespace visform;

double cpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

// n robots in rows in front of a camera at the origin looking along +x,
// turned so their rear faces point at it.
render::Scene makeScene(int n) {
  render::Scene s;
  for (int i = 0; i < n; ++i) {
    render::SceneRobot r;
    r.id = i + 1;
    const int row = i / 5;
    const int col = i % 5;
    r.pose = core::Pose2{1.2 + 0.9 * row, (col - 2) * 0.55 + 0.2 * row, 0.15 * (col - 2)};
    s.robots.push_back(r);
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  cli::Program program("visform-render-bench",
                       "Cost per frame of the synthetic camera (libs/render), as a table.");
  CLI::App& app = program.app();
  int frames = 200;
  int width = 640;
  int height = 480;
  int samples = render::RendererConfig{}.samples;
  double hfovDeg = 60.0;
  app.add_option("--frames", frames, "frames per row of the table")->check(cli::positive());
  app.add_option("--width", width, "image width")->check(cli::positive());
  app.add_option("--height", height, "image height")->check(cli::positive());
  app.add_option("--samples", samples, "MSAA samples (0 = off)")->check(cli::nonNegative());
  app.add_option("--hfov", hfovDeg, "horizontal field of view, degrees")
      ->check(cli::inRange(1.0, 170.0));
  return program.run(argc, argv, [&] {
    render::RendererConfig config;
    config.width = width;
    config.height = height;
    config.samples = samples;
    render::Renderer renderer(config);
    std::printf("renderer: %s, %dx%d, MSAA %d, %d frames per row\n", renderer.glRenderer().c_str(),
                width, height, samples, frames);
    std::printf("%-7s %-6s %-9s %10s %10s %10s %8s\n", "robots", "format", "image", "median ms",
                "p99 ms", "cpu ms", "cpu/whole");
    render::CameraSpec cam;
    cam.intrinsics = render::Intrinsics::fromFov(width, height, core::deg2rad(hfovDeg));
    cam.world_from_camera = render::cameraWorldPose(core::Pose2{}, render::CameraMount{}, 0.0);
    for (int n : {1, 3, 7, 15}) {
      const render::Scene scene = makeScene(n);
      for (render::PixelFormat fmt : {render::PixelFormat::Mono8, render::PixelFormat::Rgb8}) {
        cam.format = fmt;
        double whole_cpu = 0.0;
        for (const bool windowed : {false, true}) {
          cam.window.reset();
          if (windowed) cam.window = cv::Rect(width / 4, height / 4, width / 2, height / 2);
          for (int i = 0; i < 10; ++i)
            renderer.render(scene, cam);  // warm-up: textures, shader variants
          std::vector<double> ms;
          const double cpu0 = cpuMs();
          for (int i = 0; i < frames; ++i) {
            const auto t0 = std::chrono::steady_clock::now();
            const cv::Mat img = renderer.render(scene, cam);
            const auto t1 = std::chrono::steady_clock::now();
            ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
          }
          const double cpu = (cpuMs() - cpu0) / frames;
          if (!windowed) whole_cpu = cpu;
          std::sort(ms.begin(), ms.end());
          const double median = ms[ms.size() / 2];
          const double p99 = ms[std::min(ms.size() - 1, ms.size() * 99 / 100)];
          std::printf("%-7d %-6s %-9s %10.2f %10.2f %10.2f %8.2f\n", n,
                      fmt == render::PixelFormat::Mono8 ? "mono8" : "rgb8",
                      windowed ? "window/4" : "whole", median, p99, cpu,
                      whole_cpu > 0 ? cpu / whole_cpu : 0.0);
        }
      }
    }
    return cli::kExitOk;
  });
}
