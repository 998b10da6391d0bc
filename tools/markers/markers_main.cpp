// visform-markers: writes the marker images of one robot as PNG files at
// their physical size, so the markers of the simulation can be printed and
// glued on real robots' octagons.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "png_dpi.hpp"
#include "visform/cli/program.hpp"
#include "visform/core/error.hpp"
#include "visform/markers/face_image.hpp"

namespace {

using namespace visform;

constexpr double kMetresPerInch = 0.0254;

}  // namespace

int main(int argc, char** argv) {
  cli::Program program(
      "visform-markers",
      "Writes the marker images of robot K as PNG files at their physical size (pHYs set to the\n"
      "given DPI): one file per octagon face, DIR/robot<K>_face<S>_<family>.png, with a white\n"
      "quiet zone. Faces are octagon sides 0..7 (0 forward, counter-clockwise, 4 rear).");
  CLI::App& app = program.app();
  int robot = -1;
  double dpi = 300.0;
  std::string outDir = ".";
  std::string familyName = "visform";
  std::vector<int> faces;
  double marginMm = 10.0;
  app.add_option("--robot", robot, "robot id K")->required()->check(cli::nonNegative());
  app.add_option("--dpi", dpi, "print resolution, dots per inch")->check(cli::inRange(30.0, 4800.0));
  app.add_option("--out", outDir, "output directory (created if missing)");
  app.add_option("--family", familyName, "visform, tag36h11 or aruco4x4_50");
  app.add_option("--faces", faces, "octagon sides to write (default: the 5 rear faces 2..6)");
  app.add_option("--margin-mm", marginMm, "white margin around each marker, mm")
      ->check(cli::inRange(0.0, 200.0));
  return program.run(argc, argv, [&] {
    const markers::Family family = markers::parseFamily(familyName);
    const markers::OctagonGeometry geometry;
    if (faces.empty()) faces = geometry.faces;
    const markers::FamilyInfo info = markers::familyInfo(family);
    if (robot < 0 || robot >= info.robotCapacity()) {
      throw core::InputError("--robot " + std::to_string(robot) + ": family " + familyName +
                             " holds robots 0.." + std::to_string(info.robotCapacity() - 1));
    }
    std::filesystem::create_directories(outDir);
    const double pxPerMetre = dpi / kMetresPerInch;
    const int margin = static_cast<int>(std::lround(marginMm * 1e-3 * pxPerMetre));
    for (int face : faces) {
      if (!markers::tagId(family, robot, face)) {
        throw core::InputError("--faces " + std::to_string(face) + ": family " + familyName +
                               " has no marker for that face");
      }
      const cv::Size size = markers::markerPixelSize(family, geometry, pxPerMetre);
      cv::Mat img = markers::renderMarker(family, robot, face, size);
      cv::copyMakeBorder(img, img, margin, margin, margin, margin, cv::BORDER_CONSTANT,
                         cv::Scalar(255));
      const std::string path =
          (std::filesystem::path(outDir) / ("robot" + std::to_string(robot) + "_face" +
                                            std::to_string(face) + "_" + familyName + ".png"))
              .string();
      tools::writePngWithDpi(path, img, dpi);
      const Eigen::Vector2d mm = markers::markerSize(family, geometry) * 1e3;
      std::printf("%s  marker %.1f x %.1f mm (%d x %d px at %.0f dpi), margin %.1f mm\n",
                  path.c_str(), mm.x(), mm.y(), size.width, size.height, dpi, marginMm);
    }
    return cli::kExitOk;
  });
}
