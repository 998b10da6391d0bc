#pragma once
// The marker ID codebook of §4.2.5: one code per (robot, face), pairwise
// Hamming distance >= dmin, a read accepted when it is closer than dmin/2 to
// a codeword.

#include <cstdint>
#include <optional>
#include <vector>

#include "visform/markers/octagon_geometry.hpp"

namespace visform::markers {

// A code's cells as bits: bit i = cell i of CodeLayout (row-major from the
// top-left as seen from the front), 1 = filled (black).
using Bits = std::uint32_t;

struct CodebookSpec {
  CodeLayout layout{};
  int dmin = 6;  // §4.2.5: "dmin = 6 in our application"
  // Words with fewer than min_weight ones or zeros are left out, so an all-white
  // or all-black square (a blank panel, a dark body side) is at least min_weight
  // from every codeword and is never accepted when min_weight >= dmin/2.
  int min_weight = 6;
  // Also keep every codeword's 180° rotation at distance >= dmin from every
  // codeword (itself included), so a face read upside down is rejected, never
  // taken for another face. Faces are seen upright (cameras do not roll), so
  // the decoder never has to try rotations.
  bool reject_rotated180 = true;
  // Codeword index = robot * faces_per_robot + face, face = octagon side 0..7.
  int faces_per_robot = kOctagonSides;
};

struct Match {
  int robot = 0;
  int face = 0;      // octagon side index
  int distance = 0;  // Hamming distance between the read and the codeword
};

class Codebook {
 public:
  // The standard visform codebook: CodebookSpec{} (4×5 cells, dmin 6,
  // weights 6..14, 180°-safe), 359 codewords = 44 robots × 8 faces. Built once.
  static const Codebook& standard();

  // Deterministic lexicode: candidates are scanned in increasing numeric
  // order and a word is kept when it satisfies every rule of `spec` against
  // the words kept before it. Throws core::InputError for a bad spec
  // (layouts of more than 24 cells are refused: the scan is 2^cells).
  static Codebook generate(const CodebookSpec& spec);

  const CodebookSpec& spec() const { return spec_; }
  const CodeLayout& layout() const { return spec_.layout; }
  int dmin() const { return spec_.dmin; }
  int size() const { return static_cast<int>(words_.size()); }
  int robotCapacity() const { return size() / spec_.faces_per_robot; }
  const std::vector<Bits>& words() const { return words_; }

  // Code of (robot, face); throws core::InputError when robot is outside
  // 0..robotCapacity()-1 or face outside 0..faces_per_robot-1.
  Bits bits(int robot, int face) const;

  // Nearest codeword to `read` if its distance is < dmin/2 (ties cannot
  // happen below dmin/2). Bits above layout().bitCount() must be zero.
  std::optional<Match> match(Bits read) const;

  // Hamming distance from `read` to the nearest codeword (any distance).
  int nearestDistance(Bits read) const;

 private:
  Codebook(CodebookSpec spec, std::vector<Bits> words);
  CodebookSpec spec_;
  std::vector<Bits> words_;
};

int hamming(Bits a, Bits b);
// The code as seen after a 180° rotation of the face (bit i -> bit n-1-i).
Bits rotate180(Bits b, const CodeLayout& layout);
// Packs cells (row-major, nonzero = filled) into Bits; size must be bitCount().
Bits packBits(const std::vector<int>& cells, const CodeLayout& layout);

}  // namespace visform::markers
