#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>

#include "samplers/owen_scrambling.h"
#include "samplers/sampler_test_util.h"
#include "samplers/sobol_matrices.h"
#include "samplers/sobol_sampler.h"

namespace mcrt {
namespace {

// Bit for bit against SciPy's independent implementation: testdata/sobol_scipy_1024x16.txt,
// written by scripts/sobol/make_test_vectors.py from scipy.stats.qmc.Sobol(scramble=False).
// SciPy enumerates the sequence in Gray-code order (Antonov & Saleev 1979): its point i is
// our point i ^ (i >> 1); over any first 2^m points the two are the same set.
TEST(SobolSampler, UnscrambledMatchesScipyBitForBit) {
  std::ifstream file(MCRT_SAMPLERS_TESTDATA "/sobol_scipy_1024x16.txt");
  ASSERT_TRUE(file) << "missing test vectors";
  std::string line;
  std::getline(file, line);  // the header
  uint32_t index = 0;
  for (; std::getline(file, line); ++index) {
    std::istringstream row(line);
    uint64_t expected = 0;
    for (uint32_t dimension = 0; row >> expected; ++dimension) {
      ASSERT_EQ(sobol_bits(index ^ (index >> 1), dimension), expected) << "point " << index << " dim " << dimension;
    }
  }
  EXPECT_EQ(index, 1024u);
  const SobolSampler sampler(SobolRandomization::none, 0);
  EXPECT_EQ(sampler.get_1d({5, 6, 3}, 1), 0.25);  // point 3 of dimension 1 is 1/4, as SciPy's
}

// The Owen-scrambled path's bit-reversed points (a table for the index's low byte, column
// steps from bit 8 on) are the reversed points, below, across and far above 256.
TEST(SobolSampler, ReversedPointsAreTheReversedPoints) {
  for (uint32_t dimension = 0; dimension < kSobolDimensions; ++dimension) {
    for (uint64_t index = 0; index < 1024; ++index)
      ASSERT_EQ(sobol_bits_reversed(index, dimension), reverse_bits(sobol_bits(index, dimension)))
          << "point " << index << " dim " << dimension;
    for (uint64_t index : {0x1234'5678ull, 0xffff'ffff'ffff'ffffull, 0x8000'0000'0000'0100ull})
      ASSERT_EQ(sobol_bits_reversed(index, dimension), reverse_bits(sobol_bits(index, dimension)))
          << "point " << index << " dim " << dimension;
  }
}

// For N = 2^m, m <= 12, the first N points of dimensions (0, 1) are a (0, m, 2)-net, and both
// randomizations keep it (they map elementary intervals onto elementary intervals).
TEST(SobolSampler, ElementaryIntervalsHoldOnePointEach) {
  for (SobolRandomization randomization :
       {SobolRandomization::none, SobolRandomization::xor_shift, SobolRandomization::owen}) {
    const SobolSampler sampler(randomization, 1234);
    for (int m = 0; m <= 12; ++m) {
      EXPECT_TRUE(testing::is_zero_net(testing::points_2d(sampler, 1u << m, 0, 7, 9), m))
          << "m " << m << " randomization " << static_cast<int>(randomization);
    }
  }
}

// Dimensions past the table are Owen-scrambled copies: still stratified in 1D (the first 2^m
// points take every 2^-m interval once) but not equal to the dimension they copy.
TEST(SobolSampler, PaddedDimensionsAreScrambledCopies) {
  const SobolSampler sampler(SobolRandomization::none, 3);
  const uint32_t padded = kSobolDimensions + 5;
  std::vector<int> counts(64, 0);
  int equal = 0;
  for (uint32_t i = 0; i < 64; ++i) {
    const double value = sampler.get_1d({0, 0, i}, padded);
    ++counts[static_cast<int>(value * 64)];
    equal += value == sampler.get_1d({0, 0, i}, 5);
  }
  EXPECT_EQ(std::count(counts.begin(), counts.end(), 1), 64);
  EXPECT_LT(equal, 4);
}

// get_2d(d) is (get_1d(d), get_1d(d + 1)) at every d, as sobol_sampler.h says. An odd d starts
// no pair of its own: its two values belong to two pairs, each with its own key, and taking
// both seeds from d's pair would scramble d + 1 with the seed of d - 1.
TEST(SobolSampler, TwoDimensionalValueIsTheTwoOneDimensionalValues) {
  for (SobolRandomization randomization :
       {SobolRandomization::none, SobolRandomization::xor_shift, SobolRandomization::owen}) {
    const SobolSampler sampler(randomization, 77);
    for (uint32_t dimension = 0; dimension < kSobolDimensions + 8; ++dimension) {
      for (const PixelSample& s : {PixelSample{0, 0, 0}, PixelSample{3, 5, 1}, PixelSample{200, 17, 300}}) {
        const glm::dvec2 pair = sampler.get_2d(s, dimension);
        ASSERT_EQ(pair.x, sampler.get_1d(s, dimension)) << "dim " << dimension << " randomization " << int(randomization);
        ASSERT_EQ(pair.y, sampler.get_1d(s, dimension + 1)) << "dim " << dimension << " randomization " << int(randomization);
      }
    }
  }
}

}  // namespace
}  // namespace mcrt
