#pragma once
// Adaptive sampling's budget split. After a uniform pilot pass the rest of the budget is spent
// in `rounds` passes; before each, every pixel's relative standard deviation per sample,
// p = sigma / sqrt(mean^2 + eps), is estimated from all its samples so far and averaged over
// its 3x3 neighbourhood (less noise, and a pixel's own samples weigh only 1/9 in deciding how
// many follow them: in results/adaptive this cut the bias at 8 spp by 2.5x). Totals n_p in
// proportion to p minimize the summed relative MSE sum_p sigma_p^2 / (n_p (mean_p^2 + eps)) for
// a fixed budget (Lagrange multipliers), so a round moves each pixel toward that total: its
// samples go to the pixels below their target, in proportion to the shortfall. Later rounds
// correct what a small pilot got wrong. A share of each round can be spread evenly instead
// (defensive sampling): no pixel whose first samples all missed a rare bright path is starved.
//
// Not unbiased: a pixel's samples also decided how many samples follow them, so a pixel whose
// early samples missed a bright path keeps its low value with few samples to correct it (dark
// at small budgets); results/adaptive measures it, and how rounds and the even share change it.
#include <cstdint>
#include <vector>

#include "image/film.h"

namespace mcrt {

// Samples to add per pixel (row-major) in one round, summing exactly to `budget`: the fraction
// `uniform_share` evenly, the rest toward the totals described above. Deterministic: a pure
// function of the film's per-pixel sums and counts.
std::vector<uint32_t> allocate_adaptive_samples(const Film& film, uint64_t budget, double uniform_share);

// The image's total sample count after each of `rounds` rounds, growing geometrically from the
// pilot's `pixels * pilot_spp` to exactly `pixels * spp` (so each round multiplies the samples
// taken by the same factor, and re-estimates at the same relative stage).
std::vector<uint64_t> adaptive_round_totals(uint64_t pixels, uint32_t pilot_spp, uint32_t spp, uint32_t rounds);

}  // namespace mcrt
