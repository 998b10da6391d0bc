#pragma once
// ID recognition (§4.2.5): the cell centres of a quad found by cross ratios
// (eq 4.5–4.16), each cell averaged over a small grid of samples around its
// centre, classified filled/empty against the marker's own black border and
// the white panel around it, and matched to the codebook with the Hamming
// rule (accepted only when the distance is < dmin/2).

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "visform/markers/codebook.hpp"
#include "visform/vision/quad_detector.hpp"

namespace visform::vision {

struct CodeReaderConfig {
  int samplesPerAxis = 3;          // per cell: samplesPerAxis^2 samples (averaging filter)
  double sampleSpread = 0.5;       // sample grid span as a fraction of the cell
  double minContrast = 25.0;       // white panel - black border, grey levels
  double minBorderDark = 0.85;     // fraction of border cells darker than the mid level
  double minWhiteBright = 0.75;    // fraction of outside samples brighter than the mid level
  double quietZoneOffset = 0.35;   // outside samples this many cells beyond the edge
  double minCellPx = 1.4;          // projected cell width/height in px; smaller: unreadable
  // Grazing views: the marker's apparent width/height over its true
  // width/height (about cos of the view angle) must reach minAspectRatio.
  double markerAspect = 0.14 / 0.196;  // markers::OctagonGeometry{} faceWidth / faceHeight
  double minAspectRatio = 0.3;
  // Cells closer to the mid level than this fraction of half the contrast
  // count as erasures; a read is accepted only when
  // 2 * distance + erasures < dmin (errors and erasures both correctable).
  double erasureMargin = 0.2;
};

struct CodeRead {
  markers::Bits bits = 0;
  std::optional<markers::Match> match;
  double black = 0.0;      // border level
  double white = 0.0;      // panel level
  double contrast = 0.0;
  // Quality in [0, 1]: the smallest distance of a cell from the mid level,
  // relative to half the contrast (1 = every cell clearly black or white).
  double margin = 0.0;
  int erasures = 0;
};

enum class ReadFailure { None, TooSmall, Grazing, LowContrast, NoBorder, NoQuietZone, NoMatch, Uncertain };

class CodeReader {
 public:
  CodeReader(const markers::Codebook& codebook, const CodeReaderConfig& config = {});

  // Reads the code of `quad` in `gray`; `failure` says why nothing was read.
  std::optional<CodeRead> read(const cv::Mat& gray, const Quad& quad, ReadFailure* failure = nullptr);

  const CodeReaderConfig& config() const { return config_; }

 private:
  const markers::Codebook& codebook_;
  CodeReaderConfig config_;
  std::vector<double> cells_;
  std::vector<double> border_;
  std::vector<double> outside_;
};

// Bilinear grey value at (x, y) with pixel centres on integers; clamped to the image.
double sampleBilinear(const cv::Mat& gray, double x, double y);

}  // namespace visform::vision
