// visform-detect: runs the vision pipeline (§4.1–4.3) on an image, a video
// file or a camera and prints one JSON line per frame; with --out DIR it also
// writes annotated images (quads, IDs, robot axes).

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <optional>
#include <string>

#include "annotate.hpp"
#include "visform/cli/program.hpp"
#include "visform/core/angles.hpp"
#include "visform/core/error.hpp"
#include "visform/vision/detector.hpp"
#include "visform/vision/observation.hpp"

namespace {

using namespace visform;
using nlohmann::json;

bool isCameraIndex(const std::string& s) {
  return !s.empty() && s.size() < 4 && s.find_first_not_of("0123456789") == std::string::npos;
}

vision::PoseMethod parseMethod(const std::string& s) {
  if (s == "posit") return vision::PoseMethod::Posit;
  if (s == "pra") return vision::PoseMethod::Pra;
  if (s == "lowe") return vision::PoseMethod::Lowe;
  throw core::InputError("--method '" + s + "': expected posit, pra or lowe");
}

vision::ThresholdMethod parseThreshold(const std::string& s) {
  if (s == "modified_otsu") return vision::ThresholdMethod::ModifiedOtsu;
  if (s == "otsu") return vision::ThresholdMethod::GlobalOtsu;
  if (s == "adaptive") return vision::ThresholdMethod::Adaptive;
  throw core::InputError("--threshold '" + s + "': expected modified_otsu, otsu or adaptive");
}

json frameJson(long frame, const vision::Detections& d,
               const std::vector<vision::RobotObservation>& robots) {
  json markers = json::array();
  for (const auto& m : d.markers) {
    json corners = json::array();
    for (const auto& c : m.corners) corners.push_back({c.x, c.y});
    markers.push_back({{"robot", m.robot},
                       {"face", m.face},
                       {"hamming", m.hamming},
                       {"quality", m.quality},
                       {"contrast", m.contrast},
                       {"corners", corners}});
  }
  json obs = json::array();
  for (const auto& r : robots) {
    const auto& v = r.vars;
    obs.push_back({{"robot", r.robot},
                   {"xc", v.pc.x()},
                   {"yc", v.pc.y()},
                   {"zc", v.pc.z()},
                   {"theta_m", v.theta_m},
                   {"ell", v.ell},
                   {"theta_t", v.theta_t},
                   {"alpha", v.alpha},
                   {"theta", v.theta},
                   {"cov",
                    {{r.covariance(0, 0), r.covariance(0, 1), r.covariance(0, 2)},
                     {r.covariance(1, 0), r.covariance(1, 1), r.covariance(1, 2)},
                     {r.covariance(2, 0), r.covariance(2, 1), r.covariance(2, 2)}}},
                   {"faces", r.faces},
                   {"reproj_px", r.reproj_rms}});
  }
  return {{"frame", frame},
          {"quads", d.quads},
          {"rejected", d.rejected},
          {"markers", markers},
          {"robots", obs}};
}

}  // namespace

int main(int argc, char** argv) {
  cli::Program program(
      "visform-detect",
      "Detects visform markers in an image, a video file or a camera (given by its index) and\n"
      "prints one JSON line per frame: decoded markers (robot, face, sub-pixel corners, Hamming\n"
      "distance, quality) and, per robot seen, the pose and the formation variables ell, alpha,\n"
      "theta (eq 4.1-4.4) for the camera described by the options.");
  CLI::App& app = program.app();
  std::string input;
  std::string outDir;
  std::string methodName = "lowe";
  std::string thresholdName = "modified_otsu";
  double fovDeg = 60.0;
  std::optional<double> fx, fy, cx, cy;
  double d = 0.0, height = 0.28, tiltDeg = 0.0, panDeg = 0.0;
  std::optional<long> maxFrames;
  app.add_option("input", input, "image file, video file, or camera index (0, 1, ...)")->required();
  app.add_option("--out", outDir, "write annotated frames to this directory (created if missing)");
  app.add_option("--method", methodName, "pose method")
      ->check(CLI::IsMember({"posit", "pra", "lowe"}));
  app.add_option("--threshold", thresholdName, "binarisation")
      ->check(CLI::IsMember({"modified_otsu", "otsu", "adaptive"}));
  app.add_option("--fov", fovDeg, "horizontal field of view in degrees (when --fx is not given)")
      ->check(cli::inRange(1.0, 179.0));
  app.add_option("--fx", fx, "focal length in pixels (x; default: from --fov)")
      ->check(cli::positive());
  app.add_option("--fy", fy, "focal length in pixels (y; default: fx)")->check(cli::positive());
  app.add_option("--cx", cx, "principal point x (default image centre)");
  app.add_option("--cy", cy, "principal point y (default image centre)");
  app.add_option("--d", d, "camera offset ahead of the axle, m")->check(cli::nonNegative());
  app.add_option("--height", height, "camera height above the floor, m")->check(cli::positive());
  app.add_option("--tilt", tiltDeg, "camera tilt in degrees, positive looks down");
  app.add_option("--pan", panDeg, "camera pan in degrees, positive turns left");
  app.add_option("--max-frames", maxFrames,
                 "stop after this many frames (video, camera; default: all)")
      ->check(cli::positive());
  return program.run(argc, argv, [&] {
    vision::DetectorConfig config;
    config.threshold.method = parseThreshold(thresholdName);
    vision::Detector detector(config);
    vision::RobotObserver observer(markers::OctagonGeometry{},
                                   vision::ObserverConfig{.method = parseMethod(methodName)});
    if (!outDir.empty()) std::filesystem::create_directories(outDir);

    cv::VideoCapture capture;
    cv::Mat still;
    if (isCameraIndex(input)) {
      if (!capture.open(std::stoi(input)))
        throw core::InputError("camera " + input + ": cannot open");
    } else {
      if (!std::filesystem::exists(input)) throw core::InputError(input + ": no such file");
      still = cv::imread(input, cv::IMREAD_UNCHANGED);
      if (still.empty() && !capture.open(input)) {
        throw core::InputError(input + ": neither an image nor a video OpenCV can read");
      }
      if (!still.empty() && still.depth() != CV_8U) {
        cv::Mat eight;
        still.convertTo(eight, CV_8U, still.depth() == CV_16U ? 1.0 / 257.0 : 1.0);
        still = eight;
      }
    }

    const double pan = core::deg2rad(panDeg);
    cv::Mat frame;
    for (long n = 0; !maxFrames || n < *maxFrames; ++n) {
      if (!still.empty()) {
        if (n > 0) break;
        frame = still;
      } else if (!capture.read(frame) || frame.empty()) {
        if (n == 0) throw core::InputError(input + ": no frames could be read");
        break;
      }
      vision::CameraModel camera;
      const double f = fx.value_or(0.5 * frame.cols / std::tan(0.5 * core::deg2rad(fovDeg)));
      camera.K << f, 0.0, cx.value_or(0.5 * (frame.cols - 1)), 0.0, fy.value_or(f),
          cy.value_or(0.5 * (frame.rows - 1)), 0.0, 0.0, 1.0;
      camera.d = d;
      camera.height = height;
      camera.tilt = core::deg2rad(tiltDeg);
      const vision::Detections& det = detector.detect(frame);
      const auto robots = observer.observe(det, camera, pan);
      std::cout << frameJson(n, det, robots).dump() << "\n";
      if (!outDir.empty()) {
        char name[64];
        std::snprintf(name, sizeof name, "frame_%06ld.png", n);
        const auto path = std::filesystem::path(outDir) / name;
        if (!cv::imwrite(path.string(),
                         tools::annotate(frame, detector.lastQuads(), det, robots, camera.K))) {
          throw core::Error(path.string() + ": cannot write");
        }
      }
    }
    return cli::kExitOk;
  });
}
