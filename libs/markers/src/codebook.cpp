#include "visform/markers/codebook.hpp"

#include <algorithm>
#include <bit>
#include <string>

#include "visform/core/error.hpp"

namespace visform::markers {

namespace {

constexpr int kMaxGeneratedBits = 24;

void require(bool ok, const std::string& field, const std::string& reason) {
  if (!ok) throw core::InputError("CodebookSpec." + field + ": " + reason);
}

}  // namespace

int hamming(Bits a, Bits b) { return std::popcount(a ^ b); }

Bits rotate180(Bits b, const CodeLayout& layout) {
  const int n = layout.bitCount();
  Bits r = 0;
  for (int i = 0; i < n; ++i) {
    if ((b >> i) & 1U) r |= Bits{1} << (n - 1 - i);
  }
  return r;
}

Bits packBits(const std::vector<int>& cells, const CodeLayout& layout) {
  if (static_cast<int>(cells.size()) != layout.bitCount()) {
    throw core::InputError("packBits: " + std::to_string(cells.size()) + " cells for a " +
                           std::to_string(layout.cols) + "x" + std::to_string(layout.rows) +
                           " layout");
  }
  Bits b = 0;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (cells[i] != 0) b |= Bits{1} << i;
  }
  return b;
}

Codebook::Codebook(CodebookSpec spec, std::vector<Bits> words)
    : spec_(std::move(spec)), words_(std::move(words)) {}

const Codebook& Codebook::standard() {
  static const Codebook book = generate(CodebookSpec{});
  return book;
}

Codebook Codebook::generate(const CodebookSpec& spec) {
  const int n = spec.layout.bitCount();
  require(spec.layout.cols > 0 && spec.layout.rows > 0, "layout", "cols and rows must be positive");
  require(n <= kMaxGeneratedBits, "layout", "more than 24 cells");
  require(spec.dmin >= 1 && spec.dmin <= n, "dmin", "must be in 1..cells");
  require(spec.min_weight >= 0 && 2 * spec.min_weight <= n, "min_weight", "must be in 0..cells/2");
  require(spec.faces_per_robot >= 1, "faces_per_robot", "must be positive");

  const std::uint32_t count = std::uint32_t{1} << n;
  // Error patterns of weight < dmin: x is too close to c iff x ^ c is one of them.
  std::vector<Bits> ball;
  for (std::uint32_t e = 0; e < count; ++e) {
    if (std::popcount(e) < spec.dmin) ball.push_back(e);
  }
  std::vector<char> forbidden(count, 0);
  std::vector<Bits> words;
  for (std::uint32_t x = 0; x < count; ++x) {
    const int w = std::popcount(x);
    if (w < spec.min_weight || w > n - spec.min_weight || forbidden[x]) continue;
    const Bits r = rotate180(x, spec.layout);
    // d(rot x, c) = d(x, rot c): both are covered by marking the balls around
    // c and rot c below; what remains is the word against its own rotation.
    if (spec.reject_rotated180 && hamming(x, r) < spec.dmin) continue;
    words.push_back(x);
    for (Bits e : ball) forbidden[x ^ e] = 1;
    if (spec.reject_rotated180) {
      for (Bits e : ball) forbidden[r ^ e] = 1;
    }
  }
  return Codebook(spec, std::move(words));
}

Bits Codebook::bits(int robot, int face) const {
  if (face < 0 || face >= spec_.faces_per_robot) {
    throw core::InputError("Codebook::bits: face " + std::to_string(face) + " outside 0.." +
                           std::to_string(spec_.faces_per_robot - 1));
  }
  if (robot < 0 || robot >= robotCapacity()) {
    throw core::InputError("Codebook::bits: robot " + std::to_string(robot) + " outside 0.." +
                           std::to_string(robotCapacity() - 1) + " (codebook capacity)");
  }
  return words_[static_cast<std::size_t>(robot * spec_.faces_per_robot + face)];
}

int Codebook::nearestDistance(Bits read) const {
  int best = spec_.layout.bitCount() + 1;
  for (Bits w : words_) best = std::min(best, hamming(read, w));
  return best;
}

std::optional<Match> Codebook::match(Bits read) const {
  const int usable = robotCapacity() * spec_.faces_per_robot;
  int bestIndex = -1;
  int best = spec_.layout.bitCount() + 1;
  for (int i = 0; i < usable; ++i) {
    const int d = hamming(read, words_[static_cast<std::size_t>(i)]);
    if (d < best) {
      best = d;
      bestIndex = i;
    }
  }
  if (bestIndex < 0 || 2 * best >= spec_.dmin) return std::nullopt;  // accept d < dmin/2
  return Match{bestIndex / spec_.faces_per_robot, bestIndex % spec_.faces_per_robot, best};
}

}  // namespace visform::markers
