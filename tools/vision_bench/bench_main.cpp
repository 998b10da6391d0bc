// visform-vision-bench: renders seeded scenes (1, 3 and 7 robots; 0.3–5 m;
// bearings across the view; relative headings -90..90 deg; clean, noise
// sigma 5, fog, lighting 0.5–1.5) and runs, on identical scenes, visform's
// pipeline with each pose method, AprilTag 3 (tag36h11, decimate 1 and 2) and
// OpenCV ArUco (DICT_4X4_50), each on faces dressed in its own family, one
// thread each. Prints tables; --out writes CSV and PNG plots; --json a summary.

#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "peers.hpp"
#include "report.hpp"
#include "scenes.hpp"
#include "visform/cli/program.hpp"
#include "visform/core/angles.hpp"
#include "visform/core/error.hpp"
#include "visform/render/renderer.hpp"
#include "visform/vision/detector.hpp"
#include "visform/vision/observation.hpp"

namespace {

using namespace visform;
// This thread's CPU time: the machine is shared, and wall-clock time would
// charge other processes' work to the method under test.
struct Clock {
  using time_point = double;  // ms
  static time_point now() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
  }
};

double ms(Clock::time_point a, Clock::time_point b) { return b - a; }

constexpr double kSpecMaxRange = 3.0;  // m
constexpr double kSpecMaxHeading = 80.0 * core::kPi / 180.0;

// Scores one method's observations of one frame.
bool verbose = false;
int frameIndex = 0;

void score(bench::MethodStats& m, const bench::BenchScene& s, const bench::BenchCamera& cam,
           const vision::Detections& det, const std::vector<vision::RobotObservation>& obs,
           double frameMs) {
  m.ms_all.push_back(frameMs);
  if (s.layout == bench::Layout::Three) m.ms3.push_back(frameMs);
  for (const auto& d : det.markers) {
    ++m.detections;
    const bench::PlacedRobot* r = nullptr;
    for (const auto& p : s.robots) {
      if (p.id == d.robot) r = &p;
    }
    if (!r || !bench::faceTowardsCamera(*r, d.face, cam)) {
      ++m.wrong_ids;
      if (verbose) {
        std::cerr << "wrong id: frame " << frameIndex << " " << m.name << " robot " << d.robot
                  << " face " << d.face << (r ? " (face turned away)" : " (robot not in scene)")
                  << " hamming " << d.hamming << " quality " << d.quality << " corners "
                  << d.corners[0] << d.corners[2] << "\n";
      }
    }
  }
  if (s.layout != bench::Layout::Single) return;
  const bench::PlacedRobot& r = s.robots.front();
  const int c = static_cast<int>(s.condition);
  const int b = bench::distanceBin(r.range);
  const bool spec = r.range <= kSpecMaxRange && std::abs(r.relative_heading) <= kSpecMaxHeading;
  ++m.present[c][b];
  if (spec) ++m.spec_present[c];
  bool found = false;
  for (const auto& o : obs) {
    if (o.robot != r.id) continue;
    found = true;
    ++m.detected[c][b];
    const double ell = 100.0 * std::abs(o.vars.ell - r.ell) / r.ell;
    const double alpha = core::rad2deg(std::abs(core::angleDiff(o.vars.alpha, r.alpha)));
    const double theta = core::rad2deg(std::abs(core::angleDiff(o.vars.theta, r.theta)));
    if (s.condition == bench::Condition::Clean) m.bin_errors[b].add(ell, alpha, theta);
    if (spec) {
      ++m.spec_detected[c];
      m.spec_errors[c].add(ell, alpha, theta);
    }
    break;
  }
  if (verbose && !found && spec) {
    std::cerr << "missed: frame " << frameIndex << " " << m.name << " robot " << r.id << " range "
              << r.range << " heading " << core::rad2deg(r.relative_heading) << " markers "
              << det.markers.size();
    for (const auto& d : det.markers)
      std::cerr << " " << d.robot << "/" << d.face << " " << d.corners[0] << d.corners[2];
    std::cerr << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  cli::Program program(
      "visform-vision-bench",
      "Compares visform's marker pipeline with AprilTag 3 and OpenCV ArUco on identical rendered\n"
      "scenes: detection rate, wrong IDs, pose error per distance, ms per frame (one thread).");
  CLI::App& app = program.app();
  int frames = 2000;
  std::uint64_t seed = 1;
  std::string outDir, jsonFile, framesDir;
  app.add_option("--frames", frames, "number of scenes")->check(cli::inRange(1, 10000000));
  app.add_option("--seed", seed, "scene seed");
  app.add_option("--out", outDir, "write detection.csv, pose.csv, timing.csv and PNG plots here");
  app.add_option("--json", jsonFile, "write the summary JSON here");
  app.add_option("--save-frames", framesDir,
                 "also write the first 16 visform-dressed frames as PNG");
  bool visformOnly = false;
  std::vector<int> saveList;
  app.add_flag("--visform-only", visformOnly, "skip the peers (quick runs)");
  app.add_flag("--verbose", verbose,
               "print every wrong id, every in-spec miss and every robot dropped as physically "
               "impossible to stderr");
  app.add_option("--save", saveList, "frame numbers to save (visform-dressed) into --save-frames");
  return program.run(argc, argv, [&] {
    cv::setNumThreads(1);
    bench::BenchCamera cam;
    render::Renderer renderer(render::RendererConfig{cam.width, cam.height});
    const vision::CameraModel model{cam.intrinsics.K(), cam.mount.d, cam.mount.height,
                                    cam.mount.tilt};
    const markers::OctagonGeometry geometry;
    auto observer = [&geometry](vision::PoseMethod m, markers::Family f) {
      return vision::RobotObserver(
          geometry, vision::ObserverConfig{.method = m, .seed_frames = 0, .family = f});
    };
    vision::Detector visform;
    bench::AprilTagDetector april1(1.0), april2(2.0);
    bench::ArucoDetector aruco;
    auto lowe = observer(vision::PoseMethod::Lowe, markers::Family::Visform);
    auto posit = observer(vision::PoseMethod::Posit, markers::Family::Visform);
    auto pra = observer(vision::PoseMethod::Pra, markers::Family::Visform);
    auto aprilObs = observer(vision::PoseMethod::Lowe, markers::Family::AprilTag36h11);
    auto arucoObs = observer(vision::PoseMethod::Lowe, markers::Family::Aruco4x4_50);

    std::vector<bench::MethodStats> stats(6);
    const char* names[] = {"visform",     "visform_posit", "visform_pra",
                           "apriltag_d1", "apriltag_d2",   "aruco"};
    for (int i = 0; i < 6; ++i) stats[i].name = names[i];
    if (!framesDir.empty()) std::filesystem::create_directories(framesDir);

    // The smallest capacity among the families (ArUco: 10 robots).
    const int idRange = markers::familyInfo(markers::Family::Aruco4x4_50).robotCapacity();
    core::Rng rng(seed);
    for (int k = 0; k < frames; ++k) {
      const bench::BenchScene s = bench::makeScene(k, rng, cam, idRange);
      frameIndex = k;
      render::CameraSpec spec;
      spec.intrinsics = cam.intrinsics;
      spec.world_from_camera = render::cameraWorldPose(cam.follower, cam.mount, cam.pan);
      auto draw = [&](markers::Family f) {
        core::Rng noise(s.noise_seed);  // the same sensor noise for every family
        return renderer.render(bench::toRenderScene(s, f), spec, s.effects, noise);
      };
      const cv::Mat imgV = draw(markers::Family::Visform);
      const bool wanted = std::find(saveList.begin(), saveList.end(), k) != saveList.end();
      if (!framesDir.empty() && (wanted || (saveList.empty() && k < 16))) {
        cv::imwrite(
            (std::filesystem::path(framesDir) / ("frame_" + std::to_string(k) + ".png")).string(),
            imgV);
      }

      auto t0 = Clock::now();
      const vision::Detections& dv = visform.detect(imgV);
      auto t1 = Clock::now();
      const auto oL = lowe.observe(dv, model, cam.pan);
      auto t2 = Clock::now();
      const auto oP = posit.observe(dv, model, cam.pan);
      auto t3 = Clock::now();
      const auto oR = pra.observe(dv, model, cam.pan);
      auto t4 = Clock::now();
      if (verbose) {
        for (int r : lowe.lastImplausible())
          std::cerr << "implausible: frame " << k << " robot " << r
                    << " dropped (its body would be inside another robot's)\n";
      }
      const double detectMs = ms(t0, t1);
      score(stats[0], s, cam, dv, oL, detectMs + ms(t1, t2));
      score(stats[1], s, cam, dv, oP, detectMs + ms(t2, t3));
      score(stats[2], s, cam, dv, oR, detectMs + ms(t3, t4));
      if (visformOnly) continue;
      const cv::Mat imgA = draw(markers::Family::AprilTag36h11);
      const cv::Mat imgR = draw(markers::Family::Aruco4x4_50);

      for (int a = 0; a < 2; ++a) {
        auto& det = a == 0 ? april1 : april2;
        t0 = Clock::now();
        const vision::Detections& da = det.detect(imgA);
        const auto oa = aprilObs.observe(da, model, cam.pan);
        t1 = Clock::now();
        score(stats[3 + a], s, cam, da, oa, ms(t0, t1));
      }
      t0 = Clock::now();
      const vision::Detections& dr = aruco.detect(imgR);
      const auto orr = arucoObs.observe(dr, model, cam.pan);
      t1 = Clock::now();
      score(stats[5], s, cam, dr, orr, ms(t0, t1));
      if ((k + 1) % 500 == 0) std::cerr << "  " << k + 1 << "/" << frames << " frames\n";
    }

    if (visformOnly) stats.resize(3);
    bench::printTables(stats, frames);
    if (!outDir.empty()) {
      std::filesystem::create_directories(outDir);
      bench::writeCsv(stats, outDir);
      bench::writePlots(stats, outDir);
      std::cout << "\nwrote " << outDir << "/{detection,pose,timing}.csv and "
                << "{detection_rate,range_error,timing}.png\n";
    }
    if (!jsonFile.empty()) {
      std::ofstream f(jsonFile);
      if (!f) throw core::Error(jsonFile + ": cannot write");
      f << bench::toJson(stats, frames).dump(2) << "\n";
    }
    return cli::kExitOk;
  });
}
