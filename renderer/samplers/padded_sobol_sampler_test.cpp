#include "samplers/padded_sobol_sampler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "samplers/independent_sampler.h"
#include "samplers/sampler_test_util.h"

namespace mcrt {
namespace {

using testing::is_zero_net;
using testing::points_2d;

struct Pixel {
  uint32_t x, y;
};
constexpr Pixel kPixels[] = {{0, 0}, {5, 3}, {1000, 17}, {16383, 16383}};
constexpr uint64_t kSeeds[] = {1, 42, 0xfeedfacecafebeefull};
constexpr uint32_t kPairs[] = {0, 2, 10};

// Every power-of-two prefix of a pixel's samples, up to 2^10, is a (0, m, 2)-net in each
// dimension pair: every elementary interval of every shape holds one point (is_zero_net).
TEST(PaddedSobolSampler, EveryPowerOfTwoPrefixIsANet) {
  for (uint64_t seed : kSeeds) {
    const PaddedSobolSampler sampler(seed);
    for (const Pixel& pixel : kPixels)
      for (uint32_t dimension : kPairs)
        for (int m = 0; m <= 10; ++m)
          EXPECT_TRUE(is_zero_net(points_2d(sampler, 1u << m, dimension, pixel.x, pixel.y), m))
              << "seed " << seed << " pixel " << pixel.x << "," << pixel.y << " d " << dimension << " m " << m;
  }
}

// The check above can fail: independent points are not nets (already at 16 points).
TEST(PaddedSobolSampler, NetCheckRejectsIndependentPoints) {
  const IndependentSampler independent(1);
  for (uint32_t dimension : kPairs) EXPECT_FALSE(is_zero_net(points_2d(independent, 16, dimension, 5, 3), 4));
}

// Indices past spp (the sampler has no spp) keep forming nets on aligned blocks, up to the
// last block of the 32-bit index range.
TEST(PaddedSobolSampler, AlignedBlocksPastTheFirstAreNets) {
  const PaddedSobolSampler sampler(7);
  for (uint32_t dimension : kPairs)
    for (int m : {0, 1, 4, 7, 10})
      for (uint32_t block : {1u, 5u, 1000u, (0xffffffffu >> m)}) {
        const uint32_t first = block << m;
        EXPECT_TRUE(is_zero_net(points_2d(sampler, 1u << m, dimension, 5, 3, first), m))
            << "d " << dimension << " m " << m << " block " << block;
      }
}

// The shuffle itself: the 2^m indices of an aligned block go to 2^m distinct indices of one
// aligned block, and it is a different permutation in each pixel and pair.
TEST(PaddedSobolSampler, ShuffleMapsAlignedBlocksOntoAlignedBlocks) {
  const PaddedSobolSampler sampler(3);
  for (int m : {1, 4, 8}) {
    for (uint32_t first : {0u, 3u << m}) {
      std::set<uint32_t> blocks, low_bits;
      for (uint32_t i = first; i < first + (1u << m); ++i) {
        const uint32_t shuffled = sampler.shuffled_index({2, 9, i}, 4);
        blocks.insert(shuffled >> m);
        low_bits.insert(shuffled & ((1u << m) - 1u));
      }
      EXPECT_EQ(blocks.size(), 1u) << m;
      EXPECT_EQ(low_bits.size(), size_t{1} << m) << m;
    }
  }
}

// Sample correlation of two coordinate sequences.
double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  double mean_a = 0, mean_b = 0;
  for (size_t i = 0; i < a.size(); ++i) mean_a += a[i] / n, mean_b += b[i] / n;
  double ab = 0, aa = 0, bb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    ab += (a[i] - mean_a) * (b[i] - mean_b);
    aa += (a[i] - mean_a) * (a[i] - mean_a);
    bb += (b[i] - mean_b) * (b[i] - mean_b);
  }
  return ab / std::sqrt(aa * bb);
}

// Different pixels and different pairs get different, uncorrelated points: without the
// shuffle the first digit of every pair would be the index's lowest bit (xor a key), a
// correlation of about +-0.75 between pairs. Bound: 4 / sqrt(N), N = 1024.
TEST(PaddedSobolSampler, PixelsAndPairsAreDecorrelated) {
  const PaddedSobolSampler sampler(11);
  constexpr uint32_t kCount = 1024;
  const double bound = 4.0 / std::sqrt(static_cast<double>(kCount));
  const auto coordinates = [&](Pixel pixel, uint32_t dimension, bool second) {
    std::vector<double> values;
    for (const glm::dvec2& p : points_2d(sampler, kCount, dimension, pixel.x, pixel.y))
      values.push_back(second ? p.y : p.x);
    return values;
  };
  for (bool second : {false, true}) {
    const auto base = coordinates({5, 3}, 0, second);
    for (const auto& other : {coordinates({6, 3}, 0, second), coordinates({5, 4}, 0, second),
                              coordinates({5, 3}, 2, second), coordinates({5, 3}, 10, second)}) {
      EXPECT_LT(std::abs(correlation(base, other)), bound) << "second coordinate " << second;
      int same = 0;
      for (uint32_t i = 0; i < kCount; ++i) same += base[i] == other[i];
      EXPECT_EQ(same, 0);
    }
  }
}

// get_1d(d) is the first coordinate of get_2d(d), as in zsobol.
TEST(PaddedSobolSampler, OneDimensionalValueIsTheFirstCoordinate) {
  const PaddedSobolSampler sampler(5);
  for (uint32_t i = 0; i < 64; ++i)
    for (uint32_t dimension : {0u, 1u, 7u})
      EXPECT_EQ(sampler.get_1d({4, 1, i}, dimension), sampler.get_2d({4, 1, i}, dimension).x);
}

}  // namespace
}  // namespace mcrt
