#include <gtest/gtest.h>

#include <bit>
#include <set>

#include "visform/core/error.hpp"
#include "visform/core/rng.hpp"
#include "visform/markers/codebook.hpp"

namespace visform::markers {
namespace {

const Codebook& book() { return Codebook::standard(); }

Bits flipRandom(Bits b, int flips, int nbits, core::Rng& rng) {
  std::set<int> picked;
  while (static_cast<int>(picked.size()) < flips) picked.insert(rng.uniformInt(0, nbits - 1));
  for (int i : picked) b ^= Bits{1} << i;
  return b;
}

TEST(Codebook, PairwiseDistanceAtLeastDmin) {
  const auto& w = book().words();
  int minSeen = 100;
  for (std::size_t i = 0; i < w.size(); ++i) {
    for (std::size_t j = i + 1; j < w.size(); ++j) minSeen = std::min(minSeen, hamming(w[i], w[j]));
  }
  EXPECT_GE(minSeen, 6);
  EXPECT_EQ(book().dmin(), 6);
}

TEST(Codebook, RotatedWordsStayFarFromEveryCodeword) {
  const auto& w = book().words();
  for (Bits a : w) {
    const Bits r = rotate180(a, book().layout());
    EXPECT_EQ(rotate180(r, book().layout()), a);
    for (Bits b : w) EXPECT_GE(hamming(r, b), 6);
  }
}

TEST(Codebook, CapacityHoldsFortyRobotsWithEightFaces) {
  EXPECT_EQ(book().layout().bitCount(), 20);
  EXPECT_GE(book().size(), 320);
  EXPECT_GE(book().robotCapacity(), 40);
  std::set<Bits> distinct;
  for (int r = 0; r < book().robotCapacity(); ++r) {
    for (int f = 0; f < 8; ++f) distinct.insert(book().bits(r, f));
  }
  EXPECT_EQ(static_cast<int>(distinct.size()), book().robotCapacity() * 8);
}

TEST(Codebook, NoNearUniformWords) {
  for (Bits w : book().words()) {
    const int ones = std::popcount(w);
    EXPECT_GE(ones, 6);
    EXPECT_LE(ones, 14);
    EXPECT_EQ(w >> 20, 0U);
  }
  EXPECT_FALSE(book().match(0U).has_value());              // blank white panel
  EXPECT_FALSE(book().match((1U << 20) - 1).has_value());  // all black
}

TEST(Codebook, IsDeterministic) {
  const Codebook again = Codebook::generate(CodebookSpec{});
  EXPECT_EQ(again.words(), book().words());
}

TEST(Codebook, MapsIndexToRobotAndFace) {
  for (int r : {0, 1, 17, book().robotCapacity() - 1}) {
    for (int f = 0; f < 8; ++f) {
      const auto m = book().match(book().bits(r, f));
      ASSERT_TRUE(m.has_value());
      EXPECT_EQ(m->robot, r);
      EXPECT_EQ(m->face, f);
      EXPECT_EQ(m->distance, 0);
    }
  }
  EXPECT_THROW(book().bits(book().robotCapacity(), 0), core::InputError);
  EXPECT_THROW(book().bits(0, 8), core::InputError);
  EXPECT_THROW(book().bits(-1, 0), core::InputError);
}

TEST(Codebook, UpToTwoFlipsDecodeToTheRightFace) {
  const int robots = book().robotCapacity();
  // Exhaustive over every codeword and every 1- and 2-bit error.
  for (int r = 0; r < robots; ++r) {
    for (int f = 0; f < 8; ++f) {
      const Bits b = book().bits(r, f);
      for (int i = 0; i < 20; ++i) {
        for (int j = i; j < 20; ++j) {
          const Bits read = b ^ (Bits{1} << i) ^ (i == j ? 0U : Bits{1} << j);
          const auto m = book().match(read);
          ASSERT_TRUE(m.has_value());
          ASSERT_EQ(m->robot, r);
          ASSERT_EQ(m->face, f);
          ASSERT_EQ(m->distance, i == j ? 1 : 2);
        }
      }
    }
  }
}

TEST(Codebook, ThreeOrMoreFlipsNeverGiveAWrongFaceBeyondTheRule) {
  core::Rng rng(42);
  int threeAccepted = 0;
  int wrongAccepted = 0;
  int wrongBeyondRule = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const int r = rng.uniformInt(0, book().robotCapacity() - 1);
    const int f = rng.uniformInt(0, 7);
    const int flips = rng.uniformInt(3, 10);
    const Bits read = flipRandom(book().bits(r, f), flips, 20, rng);
    const auto m = book().match(read);
    if (!m) continue;
    if (flips == 3) ++threeAccepted;
    if (m->robot != r || m->face != f) {
      ++wrongAccepted;
      // A wrong answer is only allowed when the read really is within dmin/2 of it.
      if (hamming(read, book().bits(m->robot, m->face)) >= 3) ++wrongBeyondRule;
    }
  }
  EXPECT_EQ(threeAccepted, 0);  // 3 flips: distance 3 to its own word, >= 3 to all others
  EXPECT_EQ(wrongBeyondRule, 0);
  EXPECT_GT(wrongAccepted, 0);  // 4+ flips can land near another word; the test can see it
}

TEST(Codebook, UpsideDownReadsAreRejected) {
  core::Rng rng(7);
  for (int r = 0; r < book().robotCapacity(); ++r) {
    for (int f = 0; f < 8; ++f) {
      const Bits rot = rotate180(book().bits(r, f), book().layout());
      EXPECT_FALSE(book().match(rot).has_value());
      // Even with one flipped cell the rotated read stays >= 5 from every word.
      EXPECT_FALSE(book().match(flipRandom(rot, 1, 20, rng)).has_value());
    }
  }
}

TEST(Codebook, PackBitsFollowsRowMajorLayout) {
  std::vector<int> cells(20, 0);
  cells[0] = 1;   // top-left
  cells[7] = 1;   // row 1, col 3
  cells[19] = 1;  // bottom-right
  EXPECT_EQ(packBits(cells, CodeLayout{}), (1U << 0) | (1U << 7) | (1U << 19));
  EXPECT_THROW(packBits(std::vector<int>(19, 0), CodeLayout{}), core::InputError);
}

TEST(Codebook, RejectsBadSpecs) {
  CodebookSpec s;
  s.layout.cols = 5;
  s.layout.rows = 5;  // 25 cells: scan too large
  EXPECT_THROW(Codebook::generate(s), core::InputError);
  CodebookSpec t;
  t.dmin = 0;
  EXPECT_THROW(Codebook::generate(t), core::InputError);
}

}  // namespace
}  // namespace visform::markers
