#include "render/adaptive.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace mcrt {
namespace {

// Keeps the relative error finite on black pixels (the same 0.01 as the relative MSE metric).
constexpr double kRelativeEpsilon = 0.01;

// Relative standard deviation per sample, averaged over the channels as variances.
double relative_deviation(const PixelStats& stats) {
  double relative = 0.0;
  for (int c = 0; c < 3; ++c) {
    // Per-sample variance from the variance of the mean.
    const double variance = stats.variance_of_mean[c] * double(stats.samples);
    relative += variance / (stats.mean[c] * stats.mean[c] + kRelativeEpsilon);
  }
  return std::sqrt(relative / 3.0);
}

// Whole samples summing exactly to `budget` from real-valued shares that sum to it:
// largest-remainder rounding, ties broken by pixel index.
std::vector<uint32_t> round_shares(const std::vector<double>& shares, uint64_t budget) {
  const size_t count = shares.size();
  std::vector<uint32_t> whole(count);
  std::vector<double> remainder(count);
  uint64_t assigned = 0;
  for (size_t i = 0; i < count; ++i) {
    whole[i] = uint32_t(std::floor(shares[i]));
    remainder[i] = shares[i] - whole[i];
    assigned += whole[i];
  }
  std::vector<size_t> order(count);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return remainder[a] > remainder[b]; });
  // The floors sum to at most the budget; rounding in the shares' sum can only add to the gap.
  for (size_t k = 0; assigned < budget; ++k, ++assigned) ++whole[order[k % count]];
  return whole;
}

// The mean over each pixel's 3x3 neighbourhood (clipped at the border).
std::vector<double> smoothed_3x3(const std::vector<double>& values, int width, int height) {
  std::vector<double> smoothed(values.size());
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      double sum = 0.0;
      int count = 0;
      for (int v = std::max(0, y - 1); v <= std::min(height - 1, y + 1); ++v)
        for (int u = std::max(0, x - 1); u <= std::min(width - 1, x + 1); ++u, ++count)
          sum += values[size_t(v) * width + u];
      smoothed[size_t(y) * width + x] = sum / count;
    }
  return smoothed;
}

}  // namespace

std::vector<uint32_t> allocate_adaptive_samples(const Film& film, uint64_t budget, double uniform_share) {
  const int width = film.width(), height = film.height();
  const size_t pixel_count = size_t(width) * height;
  std::vector<double> priority(pixel_count), taken(pixel_count);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const PixelStats stats = film.pixel_stats(x, y);
      priority[size_t(y) * width + x] = relative_deviation(stats);
      taken[size_t(y) * width + x] = double(stats.samples);
    }
  // From a few samples a pixel's own estimate is noisy, and when a pixel's own samples alone
  // decide how many follow them the image darkens (adaptive.h): smoothed, they weigh 1/9.
  priority = smoothed_3x3(priority, width, height);
  const double priority_sum = std::accumulate(priority.begin(), priority.end(), 0.0);
  // Nothing looks noisy: spend the whole round evenly.
  const double even = priority_sum > 0.0 ? uniform_share : 1.0;
  // Each pixel's shortfall against its total in proportion to its priority after this round.
  // They sum to at least the budget (the targets sum to what is taken plus the budget), so
  // scaling them to the budget never overshoots a target.
  const double after = std::accumulate(taken.begin(), taken.end(), 0.0) + double(budget);
  std::vector<double> shortfall(pixel_count, 0.0);
  double shortfall_sum = 0.0;
  if (even < 1.0) {
    for (size_t i = 0; i < pixel_count; ++i) {
      shortfall[i] = std::max(0.0, after * priority[i] / priority_sum - taken[i]);
      shortfall_sum += shortfall[i];
    }
  }
  const double adaptive_budget = (1.0 - even) * double(budget);
  std::vector<double> shares(pixel_count);
  for (size_t i = 0; i < pixel_count; ++i)
    shares[i] = even * double(budget) / double(pixel_count) +
                (shortfall_sum > 0.0 ? adaptive_budget * shortfall[i] / shortfall_sum : 0.0);
  return round_shares(shares, budget);
}

std::vector<uint64_t> adaptive_round_totals(uint64_t pixels, uint32_t pilot_spp, uint32_t spp, uint32_t rounds) {
  std::vector<uint64_t> totals;
  const double growth = double(spp) / double(pilot_spp);
  uint64_t previous = pixels * pilot_spp;
  for (uint32_t r = 1; r < rounds; ++r) {
    const auto total = uint64_t(std::llround(double(pixels * pilot_spp) * std::pow(growth, double(r) / rounds)));
    previous = std::clamp(total, previous, pixels * spp);
    totals.push_back(previous);
  }
  totals.push_back(pixels * spp);
  return totals;
}

}  // namespace mcrt
