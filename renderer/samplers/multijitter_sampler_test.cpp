#include "samplers/multijitter_sampler.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "samplers/sampler_test_util.h"

namespace mcrt {
namespace {

// The strata a sample index lands in, per set of N: its 1D row of 1/N in y, its 1D column of
// 1/N in x, and its cell of the m x n grid.
struct Strata {
  std::set<int> rows_of_n, columns_of_n;
  std::set<std::pair<int, int>> cells;
};

Strata strata_of(const MultijitterSampler& sampler, uint32_t spp, uint32_t set, uint32_t dimension) {
  Strata strata;
  for (uint32_t i = 0; i < spp; ++i) {
    const glm::dvec2 p = sampler.get_2d({4, 2, set * spp + i}, dimension);
    strata.rows_of_n.insert(static_cast<int>(p.y * spp));
    strata.columns_of_n.insert(static_cast<int>(p.x * spp));
    strata.cells.insert({static_cast<int>(p.x * sampler.columns()), static_cast<int>(p.y * sampler.rows())});
  }
  return strata;
}

// N = m n: N-Rooks in both axes and one sample per cell, in the first set and later ones.
TEST(MultijitterSampler, SquareAndRectangularCountsAreMultiJittered) {
  for (uint32_t spp : {1u, 4u, 12u, 16u, 30u, 64u, 256u}) {
    const MultijitterSampler sampler(spp, 5);
    ASSERT_EQ(sampler.columns() * sampler.rows(), spp);
    for (uint32_t set = 0; set < 3; ++set)
      for (uint32_t dimension : {0u, 2u, 9u}) {
        const Strata strata = strata_of(sampler, spp, set, dimension);
        EXPECT_EQ(strata.rows_of_n.size(), spp) << "spp " << spp << " set " << set << " d " << dimension;
        EXPECT_EQ(strata.columns_of_n.size(), spp) << "spp " << spp << " set " << set << " d " << dimension;
        EXPECT_EQ(strata.cells.size(), spp) << "spp " << spp << " set " << set << " d " << dimension;
      }
  }
}

// Other N (m n > N): y keeps its N strata, and x never puts two samples in one of its m n
// columns of 1/(m n). (A cell of the m x n grid can hold two: see the header.)
TEST(MultijitterSampler, OtherCountsKeepRowsAndFineColumns) {
  for (uint32_t spp : {2u, 3u, 7u, 13u, 63u}) {
    const MultijitterSampler sampler(spp, 8);
    const uint32_t fine_columns = sampler.columns() * sampler.rows();
    ASSERT_GT(fine_columns, spp - 1);
    for (uint32_t dimension : {0u, 6u}) {
      const Strata strata = strata_of(sampler, spp, 1, dimension);
      EXPECT_EQ(strata.rows_of_n.size(), spp) << "spp " << spp;
      std::set<int> columns;
      for (uint32_t i = 0; i < spp; ++i)
        columns.insert(static_cast<int>(sampler.get_2d({4, 2, spp + i}, dimension).x * fine_columns));
      EXPECT_EQ(columns.size(), spp) << "spp " << spp;
    }
  }
}

// Which sample is in which cell is random per pixel, pair and set: the sample order is
// shuffled. Without the shuffle sample 3's row would be the same in every pixel.
TEST(MultijitterSampler, SampleOrderDiffersBetweenPixelsAndPairs) {
  const MultijitterSampler sampler(16, 9);
  std::set<int> rows_over_pixels, rows_over_pairs;
  for (uint32_t x = 0; x < 64; ++x) rows_over_pixels.insert(static_cast<int>(sampler.get_2d({x, 0, 3}, 0).y * 16));
  for (uint32_t d = 0; d < 128; d += 2) rows_over_pairs.insert(static_cast<int>(sampler.get_2d({1, 1, 3}, d).y * 16));
  // 64 draws from 16 rows leave about 16 (1 - (15/16)^64) = 15.7 rows hit; 12 is 5 s.d. below.
  EXPECT_GE(rows_over_pixels.size(), 12u);
  EXPECT_GE(rows_over_pairs.size(), 12u);
}

// The column and row permutations are random too: with identity sigma, sample i's cell column
// would always be i's unshuffled column; over pixels, the columns of a fixed shuffled
// position differ. Checked through the cell of the sample in the lowest y stratum.
TEST(MultijitterSampler, ColumnsAndSubColumnsArePermuted) {
  const MultijitterSampler sampler(16, 3);
  std::set<int> columns, sub_columns;
  for (uint32_t x = 0; x < 64; ++x)
    for (uint32_t i = 0; i < 16; ++i) {
      const glm::dvec2 p = sampler.get_2d({x, 7, i}, 4);
      if (static_cast<int>(p.y * 16) != 0) continue;  // shuffled position 0: column 0, row 0
      columns.insert(static_cast<int>(p.x * 4));
      sub_columns.insert(static_cast<int>(p.x * 16) % 4);
    }
  // 64 draws (one per pixel) from 4 columns: fewer than 3 distinct has probability about
  // 6 (1/2)^64; the identity permutations give exactly 1.
  EXPECT_GE(columns.size(), 3u);
  EXPECT_GE(sub_columns.size(), 3u);
}

// sigma and tau are independent, as the header's uniformity argument needs: over pixels, shuffled
// position 0 (column 0, row 0) lands in column sigma(0) and sub-column tau(0), and all 4 x 4
// pairs occur. Were they one permutation (one key, m = n = 4), sigma(0) = tau(0): 4 pairs.
TEST(MultijitterSampler, ColumnAndSubColumnAreIndependent) {
  const MultijitterSampler sampler(16, 4);
  std::set<std::pair<int, int>> pairs;
  for (uint32_t x = 0; x < 256; ++x)
    for (uint32_t i = 0; i < 16; ++i) {
      const glm::dvec2 p = sampler.get_2d({x, 3, i}, 2);
      if (static_cast<int>(p.y * 16) != 0) continue;
      pairs.insert({static_cast<int>(p.x * 4), static_cast<int>(p.x * 16) % 4});
    }
  // 256 draws from 16 pairs miss one with probability below 16 (15/16)^256 = 1.1e-6.
  EXPECT_EQ(pairs.size(), 16u);
}

// get_1d(d) is the y of get_2d(d), bit for bit: get_2d multiplies by 1/N where N is a power
// of two (16) and divides otherwise (12), get_1d always divides.
TEST(MultijitterSampler, OneDimensionalValueIsTheSecondCoordinate) {
  for (uint32_t spp : {12u, 16u}) {
    const MultijitterSampler sampler(spp, 5);
    for (uint32_t i = 0; i < 40; ++i)
      for (uint32_t dimension : {0u, 1u, 7u})
        EXPECT_EQ(sampler.get_1d({4, 1, i}, dimension), sampler.get_2d({4, 1, i}, dimension).y) << "spp " << spp;
  }
}

// Each thread memoizes a set's key, sigma and tau per dimension (multijitter_sampler.cpp); a
// value must not depend on what was asked before it. The same requests, first in render order
// (each pixel's samples in turn) and then shuffled among samplers that differ only in their
// count or seed, pixels that share a row or a column, dimensions that share a memo slot (2 and
// 66) and sets 0 and 1, give the same bits.
TEST(MultijitterSampler, ValuesDoNotDependOnTheOrderOfRequests) {
  const MultijitterSampler samplers[] = {MultijitterSampler(16, 5), MultijitterSampler(64, 5),
                                         MultijitterSampler(16, 6), MultijitterSampler(30, 5)};
  struct Request {
    int sampler;
    PixelSample sample;
    uint32_t dimension;
    glm::dvec2 value;
  };
  std::vector<Request> requests;
  for (int k = 0; k < 4; ++k)
    for (const auto& [x, y] : {std::pair(0u, 1u), std::pair(1u, 1u), std::pair(1u, 0u)})
      for (uint32_t i = 0; i < 128; ++i)
        for (uint32_t dimension : {0u, 2u, 66u}) {
          const PixelSample sample{x, y, i};
          requests.push_back({k, sample, dimension, samplers[k].get_2d(sample, dimension)});
        }
  std::mt19937 shuffle(17);
  std::shuffle(requests.begin(), requests.end(), shuffle);
  int differing = 0;
  for (const Request& r : requests) differing += samplers[r.sampler].get_2d(r.sample, r.dimension) != r.value;
  EXPECT_EQ(differing, 0) << "of " << requests.size();
}

}  // namespace
}  // namespace mcrt
