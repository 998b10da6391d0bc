#pragma once
// ID recognition (§4.2.5): the cell centres of a quad found by cross ratios
// (eq 4.5–4.16), each cell averaged over a small grid of samples around its
// centre, classified filled/empty against the marker's own black border and
// the white panel around it, and matched to the codebook with the Hamming
// rule (accepted only when the distance is < dmin/2).

#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "visform/markers/codebook.hpp"
#include "visform/vision/quad_detector.hpp"

namespace visform::vision {

struct CodeReaderConfig {
  int samples_per_axis = 3;     // per cell: samples_per_axis^2 samples (averaging filter)
  double sample_spread = 0.5;  // sample grid span as a fraction of the cell
  double min_contrast = 25.0;  // white panel - black border, grey levels
  // Occlusion guards: a quad closed by another robot's edge has light code
  // cells where its border should be, or a dark body where its white panel
  // should be. Every border cell must be darker than the mid level, and this
  // fraction of the samples just outside the edge brighter.
  double min_border_dark = 1.0;
  double min_white_bright = 0.9;
  double quiet_zone_offset = 0.35;  // outside samples this many cells beyond the edge
  double min_cell_px = 1.4;         // projected cell width/height in px; smaller: unreadable
  // Grazing views: the marker's apparent width/height over its true
  // width/height (about cos of the view angle) must reach min_aspect_ratio.
  double marker_aspect = 0.14 / 0.196;  // markers::OctagonGeometry{} face_width / face_height
  double min_aspect_ratio = 0.3;
  // Cells closer to the mid level than this fraction of half the contrast
  // count as erasures; a read is accepted only when
  // 2 * distance + erasures < dmin (errors and erasures both correctable).
  double erasure_margin = 0.2;
  // Largest accepted Hamming distance. The §4.2.5 rule (< dmin/2) allows 2
  // for dmin = 6; partial occlusions by other robots produce distance-2
  // reads now and then (visform-vision-bench, 7-robot scenes), so the
  // default accepts at most 1. -1 = the plain dmin/2 rule.
  int max_hamming = 1;
};

struct CodeRead {
  markers::Bits bits = 0;
  std::optional<markers::Match> match;
  double black = 0.0;  // border level
  double white = 0.0;  // panel level
  double contrast = 0.0;
  // Quality in [0, 1]: the smallest distance of a cell from the mid level,
  // relative to half the contrast (1 = every cell clearly black or white).
  double margin = 0.0;
  int erasures = 0;
};

enum class ReadFailure {
  None,
  TooSmall,
  Grazing,
  LowContrast,
  NoBorder,
  NoQuietZone,
  NoMatch,
  Uncertain
};

class CodeReader {
 public:
  CodeReader(const markers::Codebook& codebook, const CodeReaderConfig& config = {});

  // Reads the code of `quad` in `gray`; `failure` says why nothing was read.
  std::optional<CodeRead> read(const cv::Mat& gray, const Quad& quad,
                               ReadFailure* failure = nullptr);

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
