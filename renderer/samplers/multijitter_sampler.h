#pragma once
// `multijitter`: correlated multi-jittered sampling (Kensler 2013, "Correlated Multi-Jittered
// Sampling", Pixar TM 13-01; Mitsuba 3's `multijitter`), the chapter's jittered sampling and
// N-Rooks (Sec. 15.2.1) at once. No options.
//
// The N = samples_per_pixel samples of a 2D request (d, d + 1) fill a grid of m columns by
// n rows, m = floor(sqrt(N)) and n = ceil(N / m). Sample i goes to the shuffled position
// s = pi(i), a random permutation of 0..N-1, and
//   y = (s + jy) / N                                   one sample in each of N rows of 1/N,
//   x = (sigma(s mod m) * n + tau(s div m) + jx) / (m n)
// with sigma a random permutation of the m columns, tau one of the n rows and jx, jy uniform
// jitter. When N = m n, x too has one sample in each of N columns of 1/N (N-Rooks in both
// axes), and each of the m x n cells holds one sample (jittered). For other N, y keeps its N
// strata and x has at most one sample in each of its m n columns of 1/(m n) (s -> (s mod m,
// s div m) is one-to-one, and so are sigma and tau), but a cell can hold two samples: a cell
// row spans N/n of y's strata, not a whole number of them, so the jitter decides (at N = 7,
// m = 2, n = 4, for about a quarter of the keys). Kensler's "correlated" choice is tau: one row
// permutation for all columns, rather than one per column, which his measurements found to
// converge faster.
//
// Every sample is uniform on [0, 1)^2 for any N: pi(i) is uniform over the keys, so y is; x is
// uniform given pi(i), since sigma's and tau's images are uniform and jx is, whatever pi(i) is.
// The permutations and jitter are keyed by (seed, pixel, d, set), so pairs and pixels are
// decorrelated: the set's key itself keys pi (as jittered_stratum does, so get_1d is y), and
// derived_key's outputs under it, each an independent uniform 64-bit word, key the jitter of
// each position and sigma and tau (one hash each, 4 per get_2d; each thread memoizes the set's
// key, sigma and tau while a pixel's samples run, multijitter_sampler.cpp); indices >= N
// continue with further independent sets of N (sample_sets.h).
// get_1d(d) is get_2d(d).y, the 1D jittered stratum alone.
#include "samplers/hashed_permutation.h"
#include "samplers/sample_keys.h"
#include "samplers/sampler.h"

namespace mcrt {

class MultijitterSampler final : public Sampler {
 public:
  MultijitterSampler(uint32_t samples_per_pixel, uint64_t seed);
  double get_1d(const PixelSample& s, uint32_t dimension) const override;
  glm::dvec2 get_2d(const PixelSample& s, uint32_t dimension) const override;

  uint32_t columns() const { return columns_.divisor(); }
  uint32_t rows() const { return rows_; }

 private:
  FastDivider count_;
  FastDivider columns_;
  uint32_t rows_;
  PermutationDomain sample_order_;  // pi, over the N samples of a set
  PermutationDomain column_order_;  // sigma, over the m columns
  PermutationDomain row_order_;     // tau, over the n rows
  double inverse_cells_;  // 1 / (m n)
  double inverse_count_;  // 1 / N when N is a power of two (then exact), else 0
  uint64_t seed_key_;
};

}  // namespace mcrt
